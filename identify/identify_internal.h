// The pieces of Identify() (include/railopt/identify/identify.h), shared by the files of this
// library and by nothing else. One fit runs through them in order:
//   inputs (identify_inputs.cc)       ValidateInputs
//   setup (identify_setup.cc)         FitSetup, CheckInitialValues, BuildProblem
//   solve (identify_solve.cc)         Solve, JacobianAtSolution
//   covariance (identify_covariance.cc)  Bread, SandwichCovariance, ParametersInKeyUnits
//   diagnostics (identify_diagnostics.cc)  ChannelFits, GoodnessOfFit,
//                                     IdentifiabilityWarnings, ParameterWarnings
// Scaled coordinates x: see Coordinate. Raw residuals: the standardized
// residuals of the cost before the robust loss, per run channel-major.
#pragma once

#include <ceres/ceres.h>
#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <railopt/core/format.h>
#include <railopt/identify/identify.h>

namespace railopt::identify::internal {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number for messages and reports: `digits` significant digits, "n/a" when
// not finite.
inline std::string Number(double value, int digits = 4) { return ReportNumber(value, digits); }

// ------------------------------------------------------------ setup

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

// The standardized residual of the cost (include/railopt/identify/identify.h) for one run's
// degrees of freedom.
struct ResidualForm {
  SpectralCost cost = SpectralCost::kLogSpectral;
  double nu = 40.0;
  double log_bias = 0.0;   // psi(nu/2) - ln(nu/2)
  double log_scale = 1.0;  // 1 / sqrt(psi1(nu/2))

  ResidualForm(SpectralCost c, double edof);
  // Standardized residual of a measurement against the model (both > 0).
  double operator()(double measured, double model) const;
};

// Per-bin robust loss applied to the residual itself: r' = sign(r) sqrt(rho(r^2)),
// so that 1/2 sum r'^2 = 1/2 sum rho(r^2). Ceres applies a LossFunction to a whole
// residual block, and a run is one block (one model evaluation serves all its
// bins), hence the loss is folded into the residual here.
class BinLoss {
 public:
  BinLoss(RobustLoss loss, double scale);
  double operator()(double r) const;

 private:
  std::unique_ptr<ceres::LossFunction> loss_;
};

// The frequencies at which the model is evaluated for a run, and for each bin the
// weights of the window average over them.
struct EvaluationGrid {
  std::vector<double> f_hz;                                  // model frequencies (> 0)
  std::vector<std::vector<std::pair<size_t, double>>> bins;  // per bin: (index, weight)
};
// `average`: the Hann window average (IdentifyOptions::window_average); else
// the bin centres themselves.
EvaluationGrid MakeGrid(const std::vector<double>& frequency_hz, bool average);

// One run of the fit: what its Ceres residual block evaluates.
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

  // Model PSDs (window-averaged, per channel and bin) at scaled coordinates x;
  // false with *reason on a model failure.
  bool ModelPsd(const double* x, std::vector<std::vector<double>>* psd, std::string* reason) const;
  // Raw residuals into out[size()]; the model PSDs into *psd_out if given.
  bool Residuals(const double* x, double* out, std::vector<std::vector<double>>* psd_out) const;
  int size() const { return static_cast<int>(run->channels.size() * run->frequency_hz.size()); }
};

// Everything one fit shares: the coordinates, the point x (initial values, then
// the solution), the loss, the evaluation counter and the runs' contexts, which
// point into it (hence neither copyable nor movable).
struct FitSetup {
  FitSetup(const SpectralModel& model, const std::vector<FitRun>& runs,
           const std::vector<FitParameter>& parameters, const IdentifyOptions& options);
  FitSetup(const FitSetup&) = delete;
  FitSetup& operator=(const FitSetup&) = delete;
  size_t size() const { return coordinates.size(); }  // parameters fitted

  const std::vector<FitParameter>& parameters;
  std::vector<Coordinate> coordinates;
  std::vector<double> x;
  BinLoss loss;
  std::atomic<int> evaluations{0};
  std::vector<RunContext> contexts;
};

// identify_inputs.cc: the UserErrors of Identify() (include/railopt/identify/identify.h).
void ValidateInputs(const SpectralModel& model, const std::vector<FitRun>& runs,
                    const std::vector<FitParameter>& parameters);

// UserError naming the run when the model fails at the initial values.
void CheckInitialValues(const FitSetup& setup);
// One residual block per run (numeric derivatives), bounds [1, ScaledUpper()].
std::vector<ceres::ResidualBlockId> BuildProblem(const IdentifyOptions& options, FitSetup* setup,
                                                 ceres::Problem* problem);

// ------------------------------------------------------------ solve

// Levenberg-Marquardt from setup->x (which receives the solution); fills the
// costs, iterations, termination and Ceres' report, and warns when the fit did
// not converge.
void Solve(const IdentifyOptions& options, ceres::Problem* problem, IdentifySummary* summary);
// Jacobian of the residuals after the loss in scaled coordinates at the current
// point (empty if the evaluation fails); sets summary->residuals.
Eigen::MatrixXd JacobianAtSolution(const std::vector<ceres::ResidualBlockId>& blocks,
                                   ceres::Problem* problem, IdentifySummary* summary);

// ------------------------------------------------------------ covariance

// (J^T J)^-1 in scaled coordinates by ceres::Covariance (dense SVD); empty, with a
// warning, when it fails.
Eigen::MatrixXd Bread(const IdentifyOptions& options, const FitSetup& setup,
                      ceres::Problem* problem, IdentifySummary* summary);
// The sandwich B (J^T R J) B in scaled coordinates, R the correlation of the raw
// residuals (window and channels); empty when the bread is, or the Jacobian
// does not match the residuals. Sets channel_correlation, covariance_ok and
// effective_parameters.
Eigen::MatrixXd SandwichCovariance(const FitSetup& setup, const IdentifyOptions& options,
                                   const Eigen::MatrixXd& bread, const Eigen::MatrixXd& jacobian,
                                   const std::vector<std::vector<double>>& raw,
                                   IdentifySummary* summary);
// The fitted parameters in the keys' units (delta method: standard errors,
// intervals, at_bound) and, when cov_x is not empty, the covariance and
// correlation matrices.
void ParametersInKeyUnits(const FitSetup& setup, const IdentifyOptions& options,
                          const Eigen::MatrixXd& cov_x, IdentifySummary* summary);

// ------------------------------------------------------------ diagnostics

// Final model PSDs and raw residuals: one ChannelFit per channel of each run
// (a warning for a run whose model fails). Returns the raw residuals per run
// (zeros for a failed run) and adds their sum of squares to *chi_square.
std::vector<std::vector<double>> ChannelFits(const FitSetup& setup, const IdentifyOptions& options,
                                             IdentifySummary* summary, double* chi_square);
// effective_parameters (the parameter count without a covariance),
// chi_square_dof and reduced_chi_square.
void GoodnessOfFit(size_t parameters, double chi_square, IdentifySummary* summary);
// Singular values and condition number of the column-normalized Jacobian;
// warnings for a zero column and for an ill-conditioned Jacobian, naming the
// weakest direction.
void IdentifiabilityWarnings(const std::vector<FitParameter>& parameters,
                             const Eigen::MatrixXd& jacobian, const IdentifyOptions& options,
                             IdentifySummary* summary);
// Warnings for parameters at a bound and for strongly correlated pairs.
void ParameterWarnings(const IdentifyOptions& options, IdentifySummary* summary);

}  // namespace railopt::identify::internal
