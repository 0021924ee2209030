#include "identify/identify.h"

#include <ceres/ceres.h>
#include <algorithm>
#include <atomic>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "signal/welch.h"

namespace railopt::identify {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------ coordinates

// Scaled coordinate of a parameter: x in [1, 1 + ln(upper/lower)] (log) or [1, 2]
// (linear). Kept away from 0 because Ceres' numeric differences step relative to
// |x| (with a floor of sqrt(eps)).
struct Coordinate {
  double lower = 0.0, upper = 1.0;
  bool log = true;
  double ToScaled(double p) const {
    return log ? 1.0 + std::log(p / lower) : 1.0 + (p - lower) / (upper - lower);
  }
  double FromScaled(double x) const {
    return log ? lower * std::exp(x - 1.0) : lower + (x - 1.0) * (upper - lower);
  }
  double Derivative(double x) const { return log ? FromScaled(x) : upper - lower; }
  double ScaledUpper() const { return log ? 1.0 + std::log(upper / lower) : 2.0; }
};

// ------------------------------------------------------------ residuals

struct ResidualForm {
  SpectralCost cost = SpectralCost::kLogSpectral;
  double nu = 40.0;
  double log_bias = 0.0;   // psi(nu/2) - ln(nu/2)
  double log_scale = 1.0;  // 1 / sqrt(psi1(nu/2))

  explicit ResidualForm(SpectralCost c, double edof) : cost(c), nu(edof) {
    log_bias = boost::math::digamma(nu / 2.0) - std::log(nu / 2.0);
    log_scale = 1.0 / std::sqrt(boost::math::trigamma(nu / 2.0));
  }
  // Standardized residual of a measurement against the model (both > 0).
  double operator()(double measured, double model) const {
    if (cost == SpectralCost::kLogSpectral) {
      return (std::log(measured) - std::log(model) - log_bias) * log_scale;
    }
    const double x = measured / model;
    const double deviance = std::max(0.0, nu * (x - std::log(x) - 1.0));
    return std::copysign(std::sqrt(deviance), x - 1.0);
  }
};

// Per-bin robust loss applied to the residual itself: r' = sign(r) sqrt(rho(r^2)),
// so that 1/2 sum r'^2 = 1/2 sum rho(r^2). Ceres applies a LossFunction to a whole
// residual block, and a run is one block (one model evaluation serves all its
// bins), hence the loss is folded into the residual here.
class BinLoss {
 public:
  BinLoss(RobustLoss loss, double scale) {
    if (loss == RobustLoss::kHuber) loss_ = std::make_unique<ceres::HuberLoss>(scale);
    if (loss == RobustLoss::kCauchy) loss_ = std::make_unique<ceres::CauchyLoss>(scale);
  }
  double operator()(double r) const {
    if (!loss_) return r;
    double rho[3];
    loss_->Evaluate(r * r, rho);
    return std::copysign(std::sqrt(std::max(0.0, rho[0])), r);
  }

 private:
  std::unique_ptr<ceres::LossFunction> loss_;
};

// Hann spectral kernel in bins u (continuous approximation of |W|^2 of the
// periodic Hann window, normalized by its 1.5-bin noise bandwidth).
double HannKernel(double u) {
  if (std::fabs(u) < 1e-12) return 1.0 / 1.5;
  if (std::fabs(std::fabs(u) - 1.0) < 1e-12) return 0.25 / 1.5;
  const double pu = 3.141592653589793 * u;
  const double v = std::sin(pu) / (pu * (1.0 - u * u));
  return v * v / 1.5;
}

// The frequencies at which the model is evaluated for a run, and for each bin the
// weights of the window average over them.
struct EvaluationGrid {
  std::vector<double> f_hz;                                  // model frequencies (> 0)
  std::vector<std::vector<std::pair<size_t, double>>> bins;  // per bin: (index, weight)
};

EvaluationGrid MakeGrid(const std::vector<double>& frequency_hz, bool average) {
  EvaluationGrid grid;
  grid.bins.resize(frequency_hz.size());
  if (!average || frequency_hz.size() < 2) {
    grid.f_hz = frequency_hz;
    for (size_t k = 0; k < frequency_hz.size(); ++k) grid.bins[k] = {{k, 1.0}};
    return grid;
  }
  double df = std::numeric_limits<double>::infinity();
  for (size_t k = 1; k < frequency_hz.size(); ++k)
    df = std::min(df, frequency_hz[k] - frequency_hz[k - 1]);
  constexpr int kSteps = 4, kHalfWidth = 3;  // quarter-bin steps over +-3 bins
  std::map<long long, size_t> index;         // frequency (nHz) -> model point
  for (size_t k = 0; k < frequency_hz.size(); ++k) {
    double total = 0.0;
    for (int j = -kSteps * kHalfWidth; j <= kSteps * kHalfWidth; ++j) {
      const double u = static_cast<double>(j) / kSteps;
      // A one-sided estimate folds negative frequencies onto positive ones.
      double f = std::fabs(frequency_hz[k] + u * df);
      if (f < 1e-3 * df) f = 1e-3 * df;
      const long long key = std::llround(f * 1e9);
      auto it = index.find(key);
      if (it == index.end()) it = index.emplace(key, index.size()).first;
      const double w = HannKernel(u) * (std::abs(j) == kSteps * kHalfWidth ? 0.5 : 1.0);
      grid.bins[k].emplace_back(it->second, w);
      total += w;
    }
    for (auto& [i, w] : grid.bins[k]) w /= total;  // a flat spectrum is kept exactly
  }
  // Model points in increasing frequency; remap the indices.
  std::vector<std::pair<long long, size_t>> sorted(index.begin(), index.end());
  std::vector<size_t> order(sorted.size());
  for (size_t i = 0; i < sorted.size(); ++i) {
    grid.f_hz.push_back(static_cast<double>(sorted[i].first) * 1e-9);
    order[sorted[i].second] = i;
  }
  for (auto& bin : grid.bins) {
    for (auto& [i, w] : bin) i = order[i];
  }
  return grid;
}

struct RunContext {
  const SpectralModel* model = nullptr;
  const FitRun* run = nullptr;
  const std::vector<FitParameter>* parameters = nullptr;
  const std::vector<Coordinate>* coordinates = nullptr;
  std::vector<std::string> outputs;
  ResidualForm form{SpectralCost::kLogSpectral, 40.0};
  const BinLoss* loss = nullptr;
  std::atomic<int>* evaluations = nullptr;
  EvaluationGrid grid;

  // Model PSDs at scaled coordinates x; false on a model failure.
  bool ModelPsd(const double* x, std::vector<std::vector<double>>* psd, std::string* reason) const {
    evaluations->fetch_add(1, std::memory_order_relaxed);
    ParameterSet set = run->base;
    try {
      for (size_t i = 0; i < parameters->size(); ++i) {
        set.Set((*parameters)[i].key, (*coordinates)[i].FromScaled(x[i]), (*parameters)[i].where);
      }
    } catch (const UserError& e) {
      *reason = e.what();
      return false;
    }
    std::vector<std::vector<double>> points;
    if (model->Compute(set, grid.f_hz, outputs, &points, reason) != EvaluationStatus::kOk) {
      return false;
    }
    psd->assign(points.size(), std::vector<double>(run->frequency_hz.size(), 0.0));
    for (size_t c = 0; c < points.size(); ++c) {
      if (points[c].size() != grid.f_hz.size()) {
        *reason = "model returned a PSD of the wrong size";
        return false;
      }
      for (size_t k = 0; k < grid.bins.size(); ++k) {
        double v = 0.0;
        for (const auto& [i, w] : grid.bins[k]) v += w * points[c][i];
        if (!(v > 0.0) || !std::isfinite(v)) {
          *reason = "model PSD not positive and finite";
          return false;
        }
        (*psd)[c][k] = v;
      }
    }
    return true;
  }

  // Raw standardized residuals (before the robust loss), channel-major.
  bool Residuals(const double* x, double* out, std::vector<std::vector<double>>* psd_out) const {
    std::vector<std::vector<double>> psd;
    std::string reason;
    if (!ModelPsd(x, &psd, &reason)) return false;
    size_t i = 0;
    for (size_t c = 0; c < run->channels.size(); ++c) {
      for (size_t k = 0; k < run->frequency_hz.size(); ++k) {
        out[i++] = form(run->channels[c].measured[k], psd[c][k]);
      }
    }
    if (psd_out) *psd_out = std::move(psd);
    return true;
  }

  int size() const { return static_cast<int>(run->channels.size() * run->frequency_hz.size()); }
};

// The Ceres functor of one run.
struct RunFunctor {
  const RunContext* context;
  bool operator()(double const* const* x, double* residuals) const {
    if (!context->Residuals(x[0], residuals, nullptr)) return false;
    const int n = context->size();
    for (int i = 0; i < n; ++i) {
      residuals[i] = (*context->loss)(residuals[i]);
      if (!std::isfinite(residuals[i])) return false;
    }
    return true;
  }
};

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

std::string Number(double value, int digits = 4) {
  if (!std::isfinite(value)) return "n/a";
  std::ostringstream out;
  out << std::setprecision(digits) << value;
  return out.str();
}

void ValidateInputs(const SpectralModel& model, const std::vector<FitRun>& runs,
                    const std::vector<FitParameter>& parameters) {
  if (parameters.empty()) throw UserError("identify: no parameters to fit");
  if (runs.empty()) throw UserError("identify: no data runs");
  std::set<std::string> keys;
  const ParameterSchema& schema = runs.front().base.schema();
  for (const auto& p : parameters) {
    if (!keys.insert(p.key).second) throw UserError(p.where, p.key, "parameter fitted twice");
    const ParameterSpec* spec = schema.Find(p.key);
    if (spec == nullptr)
      throw UserError(p.where, p.key, "the model has no parameter with this key");
    if (spec->kind != ParameterSpec::Kind::kReal) {
      throw UserError(p.where, p.key, "only real parameters can be fitted");
    }
    if (!std::isfinite(p.lower) || !std::isfinite(p.upper) || !(p.lower < p.upper)) {
      throw UserError(p.where, p.key, "bounds must be finite with lower < upper");
    }
    for (double bound : {p.lower, p.upper}) {
      const std::string problem = spec->Check(bound);
      if (!problem.empty()) {
        throw UserError(p.where, p.key,
                        "bound " + Number(bound, 6) + " outside the key's range: " + problem);
      }
    }
    if (!(p.initial >= p.lower && p.initial <= p.upper)) {
      throw UserError(p.where, p.key,
                      "initial " + Number(p.initial, 6) + " outside [" + Number(p.lower, 6) + ", " +
                          Number(p.upper, 6) + "]");
    }
    if (p.log_scale && !(p.lower > 0.0)) {
      throw UserError(p.where, p.key, "a log-scaled parameter needs lower > 0");
    }
  }
  std::set<std::string> names;
  for (const auto& run : runs) {
    const SourceLocation where{run.source, 0};
    if (!names.insert(run.name).second)
      throw UserError(where, "data", "duplicate run name '" + run.name + "'");
    if (&run.base.schema() != &schema) {
      RAILOPT_CHECK(run.base.schema().specs().size() == schema.specs().size(),
                    "every run of one identification uses the same model schema");
    }
    if (run.channels.empty())
      throw UserError(where, "channels", "a run needs at least one channel");
    if (run.frequency_hz.size() < 2) {
      throw UserError(where, "fit.band_hz",
                      "fewer than 2 frequencies of the data lie in the fit band");
    }
    if (!(run.edof > 0.0) || !std::isfinite(run.edof)) {
      throw UserError(where, "averages", "degrees of freedom must be > 0");
    }
    for (size_t k = 0; k < run.frequency_hz.size(); ++k) {
      if (!(run.frequency_hz[k] > 0.0) ||
          (k > 0 && !(run.frequency_hz[k] > run.frequency_hz[k - 1]))) {
        throw UserError(where, "frequency_hz", "frequencies must be > 0 and increasing");
      }
    }
    std::vector<std::string> outputs;
    for (const auto& c : run.channels) {
      outputs.push_back(c.output);
      if (c.measured.size() != run.frequency_hz.size()) {
        throw UserError(where, c.name, "channel has a different number of values than frequencies");
      }
      for (size_t k = 0; k < c.measured.size(); ++k) {
        if (!(c.measured[k] > 0.0) || !std::isfinite(c.measured[k])) {
          throw UserError(where, c.name,
                          "PSD at " + Number(run.frequency_hz[k], 6) +
                              " Hz is not positive and finite (a log-spectral or Whittle fit needs "
                              "S > 0 in the band)");
        }
      }
    }
    try {
      model.CheckOutputs(outputs);
    } catch (const UserError& e) {
      throw UserError(where, "channels", e.message().empty() ? e.what() : e.message());
    }
  }
}

Eigen::MatrixXd DenseJacobian(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[static_cast<size_t>(r)]; i < crs.rows[static_cast<size_t>(r) + 1]; ++i) {
      j(r, crs.cols[static_cast<size_t>(i)]) = crs.values[static_cast<size_t>(i)];
    }
  }
  return j;
}

}  // namespace

const char* ToString(SpectralCost cost) {
  return cost == SpectralCost::kLogSpectral ? "log-spectral" : "whittle";
}
const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}
const char* ToString(Derivatives derivatives) {
  return derivatives == Derivatives::kCentral ? "central" : "ridders";
}
const char* ToString(BinCorrelation correlation) {
  return correlation == BinCorrelation::kNone ? "none" : "hann";
}

bool IdentifyOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(loss_scale > 0.0) || !std::isfinite(loss_scale)) return fail("loss_scale must be > 0");
  if (!(relative_step > 0.0 && relative_step <= 0.1))
    return fail("relative_step must be in (0, 0.1]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance > 0.0) || !(gradient_tolerance > 0.0) || !(parameter_tolerance > 0.0)) {
    return fail("tolerances must be > 0");
  }
  if (!(confidence_level > 0.0 && confidence_level < 1.0))
    return fail("confidence_level must be in (0, 1)");
  if (!(correlation_warning > 0.0 && correlation_warning < 1.0)) {
    return fail("correlation_warning must be in (0, 1)");
  }
  if (!(condition_warning > 1.0)) return fail("condition_warning must be > 1");
  if (threads < 1) return fail("threads must be >= 1");
  return true;
}

IdentifySummary Identify(const SpectralModel& model, const std::vector<FitRun>& runs,
                         const std::vector<FitParameter>& parameters,
                         const IdentifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw UserError("identify options: " + error);
  ValidateInputs(model, runs, parameters);

  const size_t n = parameters.size();
  std::vector<Coordinate> coordinates(n);
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) {
    coordinates[i] = Coordinate{parameters[i].lower, parameters[i].upper, parameters[i].log_scale};
    x[i] = coordinates[i].ToScaled(parameters[i].initial);
  }
  const BinLoss loss(options.loss, options.loss_scale);
  std::atomic<int> evaluations{0};
  std::vector<RunContext> contexts;
  contexts.reserve(runs.size());
  for (const auto& run : runs) {
    RunContext c;
    c.model = &model;
    c.run = &run;
    c.parameters = &parameters;
    c.coordinates = &coordinates;
    for (const auto& channel : run.channels) c.outputs.push_back(channel.output);
    c.form = ResidualForm(options.cost, run.edof);
    c.loss = &loss;
    c.evaluations = &evaluations;
    c.grid = MakeGrid(run.frequency_hz,
                      options.window_average && options.bin_correlation == BinCorrelation::kHann);
    contexts.push_back(std::move(c));
  }
  // The fit cannot start from a failing model: say why, naming the run.
  for (const auto& c : contexts) {
    std::vector<std::vector<double>> psd;
    std::string reason;
    if (!c.ModelPsd(x.data(), &psd, &reason)) {
      throw UserError(
          SourceLocation{c.run->source, 0}, "parameters",
          "the model fails at the initial values for run '" + c.run->name + "': " + reason);
    }
  }

  ceres::Problem problem;
  ceres::NumericDiffOptions numeric;
  numeric.relative_step_size = options.relative_step;
  std::vector<ceres::ResidualBlockId> blocks;
  for (const auto& c : contexts) {
    ceres::DynamicCostFunction* cost = nullptr;
    if (options.derivatives == Derivatives::kCentral) {
      cost = new ceres::DynamicNumericDiffCostFunction<RunFunctor, ceres::CENTRAL>(
          new RunFunctor{&c}, ceres::TAKE_OWNERSHIP, numeric);
    } else {
      cost = new ceres::DynamicNumericDiffCostFunction<RunFunctor, ceres::RIDDERS>(
          new RunFunctor{&c}, ceres::TAKE_OWNERSHIP, numeric);
    }
    cost->AddParameterBlock(static_cast<int>(n));
    cost->SetNumResiduals(c.size());
    blocks.push_back(problem.AddResidualBlock(cost, nullptr, x.data()));
  }
  for (size_t i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(x.data(), static_cast<int>(i), 1.0);
    problem.SetParameterUpperBound(x.data(), static_cast<int>(i), coordinates[i].ScaledUpper());
  }

  ceres::Solver::Options solver;
  solver.minimizer_type = ceres::TRUST_REGION;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = options.function_tolerance;
  solver.gradient_tolerance = options.gradient_tolerance;
  solver.parameter_tolerance = options.parameter_tolerance;
  solver.num_threads = options.threads;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver, &problem, &ceres_summary);

  IdentifySummary summary;
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.iterations = static_cast<int>(ceres_summary.iterations.size()) - 1;
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.termination =
      std::string(ceres::TerminationTypeToString(ceres_summary.termination_type)) + ": " +
      ceres_summary.message;
  summary.ceres_full_report = ceres_summary.FullReport();
  if (!ceres_summary.IsSolutionUsable()) {
    summary.warnings.push_back("Ceres did not return a usable solution: " + summary.termination);
  } else if (!summary.converged) {
    summary.warnings.push_back("the fit did not converge: " + summary.termination);
  }

  // Jacobian at the solution (scaled coordinates, residuals after the loss).
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.residual_blocks = blocks;
  double cost_at_solution = 0.0;
  std::vector<double> residual_values;
  ceres::CRSMatrix crs;
  const bool evaluated =
      problem.Evaluate(evaluate, &cost_at_solution, &residual_values, nullptr, &crs);
  Eigen::MatrixXd jacobian = evaluated ? DenseJacobian(crs) : Eigen::MatrixXd();
  summary.residuals = static_cast<int>(residual_values.size());

  // Bread: (J^T J)^-1 by Ceres (dense SVD, so that a rank-deficient problem gives
  // the pseudo-inverse instead of failing; the warning then names the culprits).
  Eigen::MatrixXd bread;
  {
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    covariance_options.null_space_rank = -1;
    covariance_options.num_threads = options.threads;
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> pairs = {{x.data(), x.data()}};
    if (covariance.Compute(pairs, &problem)) {
      bread.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      std::vector<double> values(n * n);
      covariance.GetCovarianceBlock(x.data(), x.data(), values.data());
      for (size_t r = 0; r < n; ++r) {
        for (size_t c = 0; c < n; ++c) {
          bread(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * n + c];
        }
      }
    } else {
      summary.warnings.push_back("ceres::Covariance failed: the Jacobian is rank deficient");
    }
  }

  // Final model PSDs and raw residuals for the tables and the goodness of fit.
  double chi_square = 0.0;
  std::vector<std::vector<double>> raw(contexts.size());
  for (size_t r = 0; r < contexts.size(); ++r) {
    const RunContext& c = contexts[r];
    raw[r].resize(static_cast<size_t>(c.size()));
    std::vector<std::vector<double>> psd;
    if (!c.Residuals(x.data(), raw[r].data(), &psd)) {
      summary.warnings.push_back("the model failed at the solution for run '" + c.run->name + "'");
      continue;
    }
    const size_t bins = c.run->frequency_hz.size();
    const std::vector<double> edof = {c.run->edof};
    for (size_t ch = 0; ch < c.run->channels.size(); ++ch) {
      ChannelFit fit;
      fit.run = c.run->name;
      fit.channel = c.run->channels[ch].name;
      fit.output = c.run->channels[ch].output;
      fit.frequency_hz = c.run->frequency_hz;
      fit.measured = c.run->channels[ch].measured;
      fit.fitted = psd[ch];
      const signal::ConfidenceBand band =
          signal::ChiSquareBand(fit.measured, edof, options.confidence_level);
      fit.measured_lower = band.lower;
      fit.measured_upper = band.upper;
      fit.residual.assign(raw[r].begin() + static_cast<long>(ch * bins),
                          raw[r].begin() + static_cast<long>((ch + 1) * bins));
      double sum = 0.0;
      for (double v : fit.residual) sum += v * v;
      chi_square += sum;
      fit.residual_rms = std::sqrt(sum / static_cast<double>(bins));
      summary.channels.push_back(std::move(fit));
    }
  }

  // Meat: J^T R J with the correlation R of the residuals (window and channels).
  Eigen::MatrixXd cov_x;
  if (bread.size() > 0 && jacobian.rows() == summary.residuals) {
    Eigen::MatrixXd meat =
        Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    Eigen::Index offset = 0;
    for (size_t r = 0; r < contexts.size(); ++r) {
      const RunContext& c = contexts[r];
      const size_t bins = c.run->frequency_hz.size(), channels = c.run->channels.size();
      // Channel correlation at the same bin, from the residuals (clipped to [0, 0.99]:
      // the log-PSD estimates of two outputs of one input correlate as the squared
      // coherence, which is >= 0).
      Eigen::MatrixXd rho = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(channels),
                                                      static_cast<Eigen::Index>(channels));
      double mean_rho = 0.0;
      int pairs = 0;
      if (options.channel_correlation && raw[r].size() == channels * bins) {
        for (size_t a = 0; a < channels; ++a) {
          for (size_t b = a + 1; b < channels; ++b) {
            double sab = 0.0, saa = 0.0, sbb = 0.0;
            for (size_t k = 0; k < bins; ++k) {
              const double ra = raw[r][a * bins + k], rb = raw[r][b * bins + k];
              sab += ra * rb;
              saa += ra * ra;
              sbb += rb * rb;
            }
            const double value =
                std::clamp(saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : 0.0, 0.0, 0.99);
            rho(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = value;
            rho(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a)) = value;
            mean_rho += value;
            ++pairs;
          }
        }
      }
      summary.channel_correlation.push_back(pairs > 0 ? mean_rho / pairs : 0.0);
      // Bin spacing of the run: lags are counted in it (data decimated to every
      // other bin then has lag 2 between neighbours).
      double df = std::numeric_limits<double>::infinity();
      for (size_t k = 1; k < bins; ++k)
        df = std::min(df, c.run->frequency_hz[k] - c.run->frequency_hz[k - 1]);
      for (size_t a = 0; a < channels; ++a) {
        for (size_t b = 0; b < channels; ++b) {
          const double rab = rho(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
          if (rab == 0.0) continue;
          for (size_t k = 0; k < bins; ++k) {
            for (size_t l = (k >= 3 ? k - 3 : 0); l < std::min(bins, k + 4); ++l) {
              const int lag = static_cast<int>(
                  std::lround(std::fabs(c.run->frequency_hz[k] - c.run->frequency_hz[l]) / df));
              const double w = rab * WindowCorrelation(options.bin_correlation, lag);
              if (w == 0.0) continue;
              const Eigen::Index i = offset + static_cast<Eigen::Index>(a * bins + k);
              const Eigen::Index j = offset + static_cast<Eigen::Index>(b * bins + l);
              meat.noalias() += w * jacobian.row(i).transpose() * jacobian.row(j);
            }
          }
        }
      }
      offset += static_cast<Eigen::Index>(channels * bins);
    }
    cov_x = bread * meat * bread;
    summary.covariance_ok = true;
    // Effective number of fitted parameters under the residual correlation R:
    // the fitted residuals are e = (I - H) r with the hat matrix H = J B J^T, so
    // E[e^T e] = tr((I - H) R) = N - tr(H R), and tr(H R) = tr(B J^T R J) =
    // tr(B meat). Equal to p for independent residuals (R = I); here larger,
    // because the fit absorbs the correlated (smooth, common to the channels)
    // part of the noise along the Jacobian's columns (docs/identification.md,
    // "Goodness of fit": 9.7 instead of 3 for the coverage case).
    summary.effective_parameters = (bread * meat).trace();
  }
  if (!summary.covariance_ok) summary.effective_parameters = static_cast<double>(n);
  summary.chi_square_dof = static_cast<double>(summary.residuals) - summary.effective_parameters;
  summary.reduced_chi_square =
      summary.chi_square_dof > 0.0 ? chi_square / summary.chi_square_dof : kNaN;

  // Identifiability: singular values of the column-normalized Jacobian.
  std::vector<std::string> key_names;
  for (const auto& p : parameters) key_names.push_back(p.key);
  if (jacobian.rows() > 0) {
    Eigen::MatrixXd normalized = jacobian;
    for (Eigen::Index col = 0; col < normalized.cols(); ++col) {
      const double norm = normalized.col(col).norm();
      if (norm > 0.0) normalized.col(col) /= norm;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(normalized, Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    for (Eigen::Index i = 0; i < s.size(); ++i) summary.singular_values.push_back(s(i));
    summary.condition_number =
        s(s.size() - 1) > 0.0 ? s(0) / s(s.size() - 1) : std::numeric_limits<double>::infinity();
    for (Eigen::Index col = 0; col < jacobian.cols(); ++col) {
      if (jacobian.col(col).norm() == 0.0) {
        summary.warnings.push_back("the data do not depend on " +
                                   key_names[static_cast<size_t>(col)] +
                                   " at all (zero Jacobian column)");
      }
    }
    if (n > 1 && summary.condition_number > options.condition_warning) {
      const Eigen::VectorXd v = svd.matrixV().col(s.size() - 1);
      std::ostringstream message;
      message << "ill-conditioned Jacobian (condition number "
              << Number(summary.condition_number, 3) << "): the data cannot separate";
      std::string sep = " ";
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (std::fabs(v(i)) > 0.3) {
          message << sep << key_names[static_cast<size_t>(i)];
          sep = ", ";
        }
      }
      message << " (weakest direction:";
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        if (std::fabs(v(i)) > 0.05)
          message << " " << std::showpos << Number(v(i), 2) << std::noshowpos << " "
                  << key_names[static_cast<size_t>(i)];
      }
      message << ")";
      summary.warnings.push_back(message.str());
    }
  }

  // Parameters in the keys' units.
  boost::math::normal normal;
  const double z = boost::math::quantile(normal, 0.5 + options.confidence_level / 2.0);
  summary.parameters.resize(n);
  Eigen::VectorXd d(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) {
    FittedParameter& fp = summary.parameters[i];
    fp.key = parameters[i].key;
    fp.initial = parameters[i].initial;
    fp.value = coordinates[i].FromScaled(x[i]);
    d(static_cast<Eigen::Index>(i)) = coordinates[i].Derivative(x[i]);
    const double span = coordinates[i].ScaledUpper() - 1.0;
    fp.at_bound = x[i] - 1.0 < 1e-6 * span || coordinates[i].ScaledUpper() - x[i] < 1e-6 * span;
    fp.std_error = kNaN;
    fp.interval_lower = kNaN;
    fp.interval_upper = kNaN;
    if (cov_x.size() > 0) {
      const double var = cov_x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i));
      if (var >= 0.0 && std::isfinite(var)) {
        const double se_x = std::sqrt(var);
        fp.std_error = se_x * std::fabs(d(static_cast<Eigen::Index>(i)));
        if (coordinates[i].log) {
          fp.interval_lower = fp.value * std::exp(-z * se_x);
          fp.interval_upper = fp.value * std::exp(z * se_x);
        } else {
          fp.interval_lower = fp.value - z * fp.std_error;
          fp.interval_upper = fp.value + z * fp.std_error;
        }
      }
    }
    if (fp.at_bound) {
      summary.warnings.push_back(fp.key + " ended at a bound (" + Number(fp.value, 6) +
                                 "): its standard error assumes an interior optimum");
    }
  }
  if (cov_x.size() > 0) {
    summary.covariance = d.asDiagonal() * cov_x * d.asDiagonal();
    summary.correlation = summary.covariance;
    for (Eigen::Index i = 0; i < summary.correlation.rows(); ++i) {
      for (Eigen::Index j = 0; j < summary.correlation.cols(); ++j) {
        const double denominator = std::sqrt(summary.covariance(i, i) * summary.covariance(j, j));
        summary.correlation(i, j) =
            denominator > 0.0 ? summary.covariance(i, j) / denominator : kNaN;
      }
    }
    for (Eigen::Index i = 0; i < summary.correlation.rows(); ++i) {
      for (Eigen::Index j = i + 1; j < summary.correlation.cols(); ++j) {
        if (std::fabs(summary.correlation(i, j)) > options.correlation_warning) {
          summary.warnings.push_back("the data cannot separate " +
                                     key_names[static_cast<size_t>(i)] + " and " +
                                     key_names[static_cast<size_t>(j)] + " (correlation " +
                                     Number(summary.correlation(i, j), 3) + ")");
        }
      }
    }
  }
  summary.model_evaluations = evaluations.load();
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

std::string IdentifySummary::BriefReport() const {
  std::ostringstream out;
  out << "identify: " << (converged ? "converged" : "NOT converged") << ", " << iterations
      << " iterations, " << model_evaluations << " model evaluations, final cost "
      << Number(final_cost, 6) << ", reduced chi-square " << Number(reduced_chi_square, 4) << "\n";
  for (const auto& p : parameters) {
    out << "  " << p.key << " = " << Number(p.value, 6) << " +- " << Number(p.std_error, 3) << "  ["
        << Number(p.interval_lower, 5) << ", " << Number(p.interval_upper, 5) << "]"
        << (p.at_bound ? "  (at bound)" : "") << "\n";
  }
  for (const auto& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

std::string IdentifySummary::FullReport() const {
  std::ostringstream out;
  out << BriefReport();
  out << "termination: " << termination << "\n";
  out << "residuals: " << residuals << " (chi-square degrees of freedom "
      << Number(chi_square_dof, 5) << ": " << Number(effective_parameters, 4)
      << " effective parameters)"
      << ", initial cost " << Number(initial_cost, 6) << ", condition number "
      << Number(condition_number, 4) << ", wall time " << Number(wall_time_s, 3) << " s\n";
  out << "singular values (normalized Jacobian):";
  for (double s : singular_values) out << " " << Number(s, 4);
  out << "\n";
  if (correlation.size() > 0) {
    out << "correlation matrix:\n";
    for (Eigen::Index i = 0; i < correlation.rows(); ++i) {
      out << "  " << std::setw(28) << std::left << parameters[static_cast<size_t>(i)].key
          << std::right;
      for (Eigen::Index j = 0; j < correlation.cols(); ++j)
        out << std::setw(9) << Number(correlation(i, j), 3);
      out << "\n";
    }
  }
  for (size_t r = 0; r < channel_correlation.size(); ++r) {
    out << "run " << r << ": channel residual correlation " << Number(channel_correlation[r], 3)
        << "\n";
  }
  for (const auto& c : channels) {
    out << "  " << c.run << "/" << c.channel << " (" << c.output << "): residual rms "
        << Number(c.residual_rms, 4) << " over " << c.frequency_hz.size() << " bins\n";
  }
  out << ceres_full_report;
  return out.str();
}

}  // namespace railopt::identify
