// The diagnostics of a fit: measured against fitted per channel, goodness of
// fit, identifiability (singular values of the Jacobian) and the warnings
// about parameters at a bound or inseparable pairs.
#include "identify_internal.h"
#include <railopt/signal/welch.h>

namespace railopt::identify::internal {
namespace {

using Eigen::Index;

// The fit table of channel `ch` of a run from its model PSD and raw residuals;
// *sum_of_squares receives the channel's sum of squared residuals.
ChannelFit MakeChannelFit(const FitRun& run, size_t ch, const std::vector<double>& psd,
                          const std::vector<double>& raw, double confidence_level,
                          double* sum_of_squares) {
  const size_t bins = run.frequency_hz.size();
  ChannelFit fit;
  fit.run = run.name;
  fit.channel = run.channels[ch].name;
  fit.output = run.channels[ch].output;
  fit.frequency_hz = run.frequency_hz;
  fit.measured = run.channels[ch].measured;
  fit.fitted = psd;
  const std::vector<double> edof = {run.edof};
  const signal::ConfidenceBand band = signal::ChiSquareBand(fit.measured, edof, confidence_level);
  fit.measured_lower = band.lower;
  fit.measured_upper = band.upper;
  fit.residual.assign(raw.begin() + static_cast<long>(ch * bins),
                      raw.begin() + static_cast<long>((ch + 1) * bins));
  double sum = 0.0;
  for (double v : fit.residual) sum += v * v;
  fit.residual_rms = std::sqrt(sum / static_cast<double>(bins));
  *sum_of_squares = sum;
  return fit;
}

// The weakest direction (last right singular vector v) of an ill-conditioned
// Jacobian: the keys it mixes.
std::string IllConditionedWarning(double condition_number, const Eigen::VectorXd& v,
                                  const std::vector<FitParameter>& parameters) {
  std::ostringstream message;
  message << "ill-conditioned Jacobian (condition number " << Number(condition_number, 3)
          << "): the data cannot separate";
  std::string sep = " ";
  for (Index i = 0; i < v.size(); ++i) {
    if (std::fabs(v(i)) > 0.3) {
      message << sep << parameters[static_cast<size_t>(i)].key;
      sep = ", ";
    }
  }
  message << " (weakest direction:";
  for (Index i = 0; i < v.size(); ++i) {
    if (std::fabs(v(i)) > 0.05)
      message << " " << std::showpos << Number(v(i), 2) << std::noshowpos << " "
              << parameters[static_cast<size_t>(i)].key;
  }
  message << ")";
  return message.str();
}

}  // namespace

std::vector<std::vector<double>> ChannelFits(const FitSetup& setup, const IdentifyOptions& options,
                                             IdentifySummary* summary, double* chi_square) {
  std::vector<std::vector<double>> raw(setup.contexts.size());
  for (size_t r = 0; r < setup.contexts.size(); ++r) {
    const RunContext& c = setup.contexts[r];
    raw[r].resize(static_cast<size_t>(c.size()));
    std::vector<std::vector<double>> psd;
    if (!c.Residuals(setup.x.data(), raw[r].data(), &psd)) {
      summary->warnings.push_back("the model failed at the solution for run '" + c.run->name + "'");
      continue;
    }
    for (size_t ch = 0; ch < c.run->channels.size(); ++ch) {
      double sum = 0.0;
      summary->channels.push_back(
          MakeChannelFit(*c.run, ch, psd[ch], raw[r], options.confidence_level, &sum));
      *chi_square += sum;
    }
  }
  return raw;
}

void GoodnessOfFit(size_t parameters, double chi_square, IdentifySummary* summary) {
  if (!summary->covariance_ok) summary->effective_parameters = static_cast<double>(parameters);
  summary->chi_square_dof = static_cast<double>(summary->residuals) - summary->effective_parameters;
  summary->reduced_chi_square =
      summary->chi_square_dof > 0.0 ? chi_square / summary->chi_square_dof : kNaN;
}

void IdentifiabilityWarnings(const std::vector<FitParameter>& parameters,
                             const Eigen::MatrixXd& jacobian, const IdentifyOptions& options,
                             IdentifySummary* summary) {
  if (jacobian.rows() == 0) return;
  Eigen::MatrixXd normalized = jacobian;
  for (Index col = 0; col < normalized.cols(); ++col) {
    const double norm = normalized.col(col).norm();
    if (norm > 0.0) normalized.col(col) /= norm;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(normalized, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  for (Index i = 0; i < s.size(); ++i) summary->singular_values.push_back(s(i));
  summary->condition_number =
      s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
  for (Index col = 0; col < jacobian.cols(); ++col) {
    if (jacobian.col(col).norm() == 0.0) {
      summary->warnings.push_back("the data do not depend on " +
                                  parameters[static_cast<size_t>(col)].key +
                                  " at all (zero Jacobian column)");
    }
  }
  if (parameters.size() > 1 && summary->condition_number > options.condition_warning) {
    summary->warnings.push_back(IllConditionedWarning(summary->condition_number,
                                                      svd.matrixV().col(s.size() - 1), parameters));
  }
}

void ParameterWarnings(const IdentifyOptions& options, IdentifySummary* summary) {
  for (const auto& fp : summary->parameters) {
    if (fp.at_bound) {
      summary->warnings.push_back(fp.key + " ended at a bound (" + Number(fp.value, 6) +
                                  "): its standard error assumes an interior optimum");
    }
  }
  const Eigen::MatrixXd& correlation = summary->correlation;
  for (Index i = 0; i < correlation.rows(); ++i) {
    for (Index j = i + 1; j < correlation.cols(); ++j) {
      if (std::fabs(correlation(i, j)) > options.correlation_warning) {
        summary->warnings.push_back("the data cannot separate " +
                                    summary->parameters[static_cast<size_t>(i)].key + " and " +
                                    summary->parameters[static_cast<size_t>(j)].key +
                                    " (correlation " + Number(correlation(i, j), 3) + ")");
      }
    }
  }
}

}  // namespace railopt::identify::internal
