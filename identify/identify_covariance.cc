// The covariance of a fit: the bread (J^T J)^-1 by ceres::Covariance, the meat
// J^T R J with the correlation R of the residuals (window and channels), the
// sandwich, and its transformation to the keys' units (delta method).
#include <algorithm>
#include <boost/math/distributions/normal.hpp>

#include "identify_internal.h"

namespace railopt::identify::internal {
namespace {

using Eigen::Index;

Index Ix(size_t i) { return static_cast<Index>(i); }

// Correlation of the PSD estimates of bins `lag` apart.
double WindowCorrelation(BinCorrelation correlation, int lag) {
  if (lag == 0) return 1.0;
  if (correlation == BinCorrelation::kNone) return 0.0;
  // Periodic Hann: the DFT coefficients of white noise through w_t = (1 - cos)/2 have
  // correlation sum w^2 e^{-i 2 pi m t / N} / sum w^2 = -2/3 (m = 1), 1/6 (m = 2),
  // 0 beyond; a periodogram (|.|^2) correlates as its square.
  if (lag == 1) return 4.0 / 9.0;
  if (lag == 2) return 1.0 / 36.0;
  return 0.0;
}

// Channel correlation at the same bin, from one run's raw residuals (clipped to
// [0, 0.99]: the log-PSD estimates of two outputs of one input correlate as the
// squared coherence, which is >= 0). Identity when disabled or the run failed;
// *mean receives the mean over channel pairs (0 without pairs).
Eigen::MatrixXd ChannelCorrelation(const std::vector<double>& raw, size_t channels, size_t bins,
                                   bool enabled, double* mean) {
  Eigen::MatrixXd rho = Eigen::MatrixXd::Identity(Ix(channels), Ix(channels));
  double mean_rho = 0.0;
  int pairs = 0;
  if (enabled && raw.size() == channels * bins) {
    for (size_t a = 0; a < channels; ++a) {
      for (size_t b = a + 1; b < channels; ++b) {
        double sab = 0.0, saa = 0.0, sbb = 0.0;
        for (size_t k = 0; k < bins; ++k) {
          const double ra = raw[a * bins + k], rb = raw[b * bins + k];
          sab += ra * rb;
          saa += ra * ra;
          sbb += rb * rb;
        }
        const double value =
            std::clamp(saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : 0.0, 0.0, 0.99);
        rho(Ix(a), Ix(b)) = value;
        rho(Ix(b), Ix(a)) = value;
        mean_rho += value;
        ++pairs;
      }
    }
  }
  *mean = pairs > 0 ? mean_rho / pairs : 0.0;
  return rho;
}

// Adds one run's J^T R J to *meat; its rows of the Jacobian start at `offset`.
void AddRunMeat(const FitRun& run, const Eigen::MatrixXd& rho, BinCorrelation correlation,
                const Eigen::MatrixXd& jacobian, Index offset, Eigen::MatrixXd* meat) {
  const size_t bins = run.frequency_hz.size(), channels = run.channels.size();
  // Bin spacing of the run: lags are counted in it (data decimated to every
  // other bin then has lag 2 between neighbours).
  double df = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < bins; ++k)
    df = std::min(df, run.frequency_hz[k] - run.frequency_hz[k - 1]);
  for (size_t a = 0; a < channels; ++a) {
    for (size_t b = 0; b < channels; ++b) {
      const double rab = rho(Ix(a), Ix(b));
      if (rab == 0.0) continue;
      for (size_t k = 0; k < bins; ++k) {
        for (size_t l = (k >= 3 ? k - 3 : 0); l < std::min(bins, k + 4); ++l) {
          const int lag = static_cast<int>(
              std::lround(std::fabs(run.frequency_hz[k] - run.frequency_hz[l]) / df));
          const double w = rab * WindowCorrelation(correlation, lag);
          if (w == 0.0) continue;
          const Index i = offset + Ix(a * bins + k);
          const Index j = offset + Ix(b * bins + l);
          meat->noalias() += w * jacobian.row(i).transpose() * jacobian.row(j);
        }
      }
    }
  }
}

// Standard error and interval of one fitted parameter from its variance in the
// scaled coordinate (NaN when not estimable); `z` the normal quantile.
void SetUncertainty(const Coordinate& coordinate, double var, double z, double derivative,
                    FittedParameter* fp) {
  if (!(var >= 0.0 && std::isfinite(var))) return;
  const double se_x = std::sqrt(var);
  fp->std_error = se_x * std::fabs(derivative);
  if (coordinate.log) {
    fp->interval_lower = fp->value * std::exp(-z * se_x);
    fp->interval_upper = fp->value * std::exp(z * se_x);
  } else {
    fp->interval_lower = fp->value - z * fp->std_error;
    fp->interval_upper = fp->value + z * fp->std_error;
  }
}

// The covariance and correlation of the parameters in the keys' units:
// diag(d) cov_x diag(d), d the derivatives of the coordinates.
void KeyUnitCovariance(const Eigen::MatrixXd& cov_x, const Eigen::VectorXd& d,
                       IdentifySummary* summary) {
  summary->covariance = d.asDiagonal() * cov_x * d.asDiagonal();
  summary->correlation = summary->covariance;
  for (Index i = 0; i < summary->correlation.rows(); ++i) {
    for (Index j = 0; j < summary->correlation.cols(); ++j) {
      const double denominator = std::sqrt(summary->covariance(i, i) * summary->covariance(j, j));
      summary->correlation(i, j) =
          denominator > 0.0 ? summary->covariance(i, j) / denominator : kNaN;
    }
  }
}

}  // namespace

Eigen::MatrixXd Bread(const IdentifyOptions& options, const FitSetup& setup,
                      ceres::Problem* problem, IdentifySummary* summary) {
  // Dense SVD, so that a rank-deficient problem gives the pseudo-inverse instead
  // of failing; the identifiability warning then names the culprits.
  const size_t n = setup.size();
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;
  covariance_options.null_space_rank = -1;
  covariance_options.num_threads = options.threads;
  ceres::Covariance covariance(covariance_options);
  const double* x = setup.x.data();
  std::vector<std::pair<const double*, const double*>> pairs = {{x, x}};
  Eigen::MatrixXd bread;
  if (covariance.Compute(pairs, problem)) {
    bread.resize(Ix(n), Ix(n));
    std::vector<double> values(n * n);
    covariance.GetCovarianceBlock(x, x, values.data());
    for (size_t r = 0; r < n; ++r) {
      for (size_t c = 0; c < n; ++c) bread(Ix(r), Ix(c)) = values[r * n + c];
    }
  } else {
    summary->warnings.push_back("ceres::Covariance failed: the Jacobian is rank deficient");
  }
  return bread;
}

Eigen::MatrixXd SandwichCovariance(const FitSetup& setup, const IdentifyOptions& options,
                                   const Eigen::MatrixXd& bread, const Eigen::MatrixXd& jacobian,
                                   const std::vector<std::vector<double>>& raw,
                                   IdentifySummary* summary) {
  if (bread.size() == 0 || jacobian.rows() != summary->residuals) return Eigen::MatrixXd();
  const size_t n = setup.size();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(Ix(n), Ix(n));
  Index offset = 0;
  for (size_t r = 0; r < setup.contexts.size(); ++r) {
    const FitRun& run = *setup.contexts[r].run;
    const size_t bins = run.frequency_hz.size(), channels = run.channels.size();
    double mean_rho = 0.0;
    const Eigen::MatrixXd rho =
        ChannelCorrelation(raw[r], channels, bins, options.channel_correlation, &mean_rho);
    summary->channel_correlation.push_back(mean_rho);
    AddRunMeat(run, rho, options.bin_correlation, jacobian, offset, &meat);
    offset += Ix(channels * bins);
  }
  summary->covariance_ok = true;
  // Effective number of fitted parameters under the residual correlation R:
  // the fitted residuals are e = (I - H) r with the hat matrix H = J B J^T, so
  // E[e^T e] = tr((I - H) R) = N - tr(H R), and tr(H R) = tr(B J^T R J) =
  // tr(B meat). Equal to p for independent residuals (R = I); here larger,
  // because the fit absorbs the correlated (smooth, common to the channels)
  // part of the noise along the Jacobian's columns (docs/identification.md,
  // "Goodness of fit": 9.7 instead of 3 for the coverage case).
  summary->effective_parameters = (bread * meat).trace();
  return bread * meat * bread;
}

void ParametersInKeyUnits(const FitSetup& setup, const IdentifyOptions& options,
                          const Eigen::MatrixXd& cov_x, IdentifySummary* summary) {
  boost::math::normal normal;
  const double z = boost::math::quantile(normal, 0.5 + options.confidence_level / 2.0);
  const size_t n = setup.size();
  summary->parameters.resize(n);
  Eigen::VectorXd d(Ix(n));
  for (size_t i = 0; i < n; ++i) {
    const Coordinate& coordinate = setup.coordinates[i];
    const double x = setup.x[i];
    FittedParameter& fp = summary->parameters[i];
    fp.key = setup.parameters[i].key;
    fp.initial = setup.parameters[i].initial;
    fp.value = coordinate.FromScaled(x);
    d(Ix(i)) = coordinate.Derivative(x);
    const double span = coordinate.ScaledUpper() - 1.0;
    fp.at_bound = x - 1.0 < 1e-6 * span || coordinate.ScaledUpper() - x < 1e-6 * span;
    fp.std_error = kNaN;
    fp.interval_lower = kNaN;
    fp.interval_upper = kNaN;
    if (cov_x.size() > 0) SetUncertainty(coordinate, cov_x(Ix(i), Ix(i)), z, d(Ix(i)), &fp);
  }
  if (cov_x.size() > 0) KeyUnitCovariance(cov_x, d, summary);
}

}  // namespace railopt::identify::internal
