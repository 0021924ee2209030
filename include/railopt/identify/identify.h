// Parameter identification from measured output PSDs: Ceres fits model
// parameters (any numeric key of a model schema) to one-sided PSDs of several
// channels in several runs (speeds) jointly, with shared parameters, through a
// model's output spectra (SpectralModel, model/spectral.h: Model::spectral()).
// docs/identification.md gives the method and its reasons.
//
// Cost (per bin k of channel c in run r, measured S^_k with nu degrees of freedom,
// model S_k(theta)); S^_k nu / S_k is chi-square with nu dof for a Gaussian process:
//  - kLogSpectral (default): standardized log residuals
//      r_k = (ln S^_k - ln S_k - b(nu)) / sqrt(psi1(nu / 2)),
//    b(nu) = psi(nu / 2) - ln(nu / 2) (the mean of ln(chi2_nu / nu), -1/nu to first
//    order) and psi1(nu / 2) its variance (trigamma), so every residual has zero
//    mean and unit variance whatever the PSD level: weight nu/2 to first order,
//    "weighted by each PSD's degrees of freedom".
//  - kWhittle: the Whittle (chi-square) likelihood as signed deviance residuals
//      r_k = sign(x - 1) sqrt(nu (x - ln x - 1)),  x = S^_k / S_k,
//    so that 1/2 sum r_k^2 is the negative log-likelihood up to a constant.
// Derivatives: numeric, through Ceres (central differences or Ridders). A
// SpectralModel computes on double (the vehicle solves complex 15x15 systems and
// an eigenvalue problem with Eigen on double), so Ceres' Jets cannot pass
// through it.
// Parameters are fitted in scaled coordinates: log for a positive lower bound
// (stiffnesses, conicity, scales: relative steps, symmetric in ratio), linear
// normalized by the bound width otherwise.
// Covariance: ceres::Covariance gives (J^T J)^-1 (the "bread"); because
// neighbouring Welch bins are correlated through the window (Hann: periodogram
// correlation 4/9 at one bin, 1/36 at two) and channels of one run are correlated
// through the common track input, the reported covariance is the sandwich
// B (J^T R J) B with that correlation R (docs/identification.md, "Covariance").
//
// Thread safety: Identify() is reentrant; it calls the SpectralModel
// concurrently (its methods are const and must allow that, model/spectral.h),
// since runs are evaluated on `threads` threads.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/model.h>
#include <railopt/model/parameter.h>
#include <railopt/model/spectral.h>

namespace railopt::identify {

enum class SpectralCost { kLogSpectral, kWhittle };
enum class RobustLoss { kNone, kHuber, kCauchy };
enum class Derivatives { kCentral, kRidders };
// Correlation of the PSD estimates of neighbouring bins, from the window the data
// was estimated with (bins of one segment's DFT overlap through the window's
// spectrum): kHann 4/9 and 1/36 at lags 1 and 2 (periodic Hann); kNone for
// independent bins (rectangular window, or PSDs decimated to every other bin).
enum class BinCorrelation { kNone, kHann };
const char* ToString(SpectralCost cost);
const char* ToString(RobustLoss loss);
const char* ToString(Derivatives derivatives);
const char* ToString(BinCorrelation correlation);

// One parameter to fit: a real key of the model schema, in the key's unit.
struct FitParameter {
  std::string key;
  double lower = 0.0;    // finite, inside the key's schema range
  double upper = 0.0;    // finite, > lower
  double initial = 0.0;  // in [lower, upper]
  // Log coordinate (requires lower > 0). The runner defaults it to lower > 0.
  bool log_scale = true;
  SourceLocation where;  // for error messages
};

// One measured channel of a run: a model output and its measured PSD on the run's
// frequencies (unit^2/Hz of the output's unit).
struct FitChannel {
  std::string name;              // data column ("front" or "front_accel_g")
  std::string output;            // model output ("front_accel_g")
  std::vector<double> measured;  // > 0 (a zero PSD has no logarithm), finite
};

// One run (speed, track) of the ride test.
struct FitRun {
  std::string name;                  // "80mph": names the fit tables
  ParameterSet base;                 // every other model parameter of this run
  std::vector<double> frequency_hz;  // > 0, increasing, in the fit band
  std::vector<FitChannel> channels;
  double edof = 40.0;  // chi-square degrees of freedom of each bin (> 0)
  std::string source;  // data file, for messages
};

struct IdentifyOptions {
  SpectralCost cost = SpectralCost::kLogSpectral;
  RobustLoss loss = RobustLoss::kNone;
  // Scale of the robust loss in standardized residuals (log-spectral residuals have
  // unit variance, so 2 means "downweight beyond 2 sigma"), > 0.
  double loss_scale = 2.0;
  Derivatives derivatives = Derivatives::kCentral;
  // Step of the central differences relative to the scaled coordinate (which lies
  // in [1, 1 + ln(upper/lower)] or [1, 2]), in (0, 0.1]. 1e-5: truncation error
  // ~1e-10, round-off ~1e-11 for a model accurate to ~1e-15.
  double relative_step = 1e-5;
  int max_iterations = 100;            // Levenberg-Marquardt iterations, >= 1
  double function_tolerance = 1e-10;   // Ceres, > 0
  double gradient_tolerance = 1e-12;   // Ceres, > 0
  double parameter_tolerance = 1e-10;  // Ceres, > 0
  double confidence_level = 0.95;      // of the reported intervals, in (0, 1)
  BinCorrelation bin_correlation = BinCorrelation::kHann;
  // Compare the data with the model PSD averaged over the window's spectral
  // kernel at the run's bin spacing (the expected value of the Welch estimate:
  // its resolution bias at sharp peaks and steep slopes), rather than with the
  // PSD at the bin centre. Uses the window of `bin_correlation` (Hann: kernel
  // sinc^2(u) / (1 - u^2)^2 / 1.5 in bins u, over +-3 bins at quarter-bin steps,
  // so ~4x the model frequencies); kNone: no averaging.
  bool window_average = true;
  // Estimate the correlation of the channels of one run (at the same bin) from the
  // fitted residuals and use it in the covariance (common track input).
  bool channel_correlation = true;
  // Warnings: |correlation| above this names the pair, in (0, 1).
  double correlation_warning = 0.95;
  // Warnings: condition number (largest / smallest singular value of the
  // Jacobian in scaled coordinates, columns normalized) above this, > 1.
  double condition_warning = 1e4;
  int threads = 1;  // >= 1
  bool IsValid(std::string* error) const;
};

struct FittedParameter {
  std::string key;
  double initial = 0.0;
  double value = 0.0;      // key's unit
  double std_error = 0.0;  // key's unit (delta method); NaN if not estimable
  // Interval at confidence_level: exp of the symmetric interval in ln(value) for a
  // log parameter (so it stays positive), value +- z se for a linear one.
  double interval_lower = 0.0, interval_upper = 0.0;
  bool at_bound = false;  // within 1e-6 (scaled) of lower or upper
};

// Measured against fitted for one channel of one run (the fit_<run>_<channel> table).
struct ChannelFit {
  std::string run, channel, output;
  std::vector<double> frequency_hz, measured, fitted;
  std::vector<double> measured_lower, measured_upper;  // chi-square band of the measurement
  std::vector<double> residual;                        // the standardized residual of the cost
  double residual_rms = 0.0;
};

struct IdentifySummary {
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd covariance;           // key units; empty if not computed
  Eigen::MatrixXd correlation;          // of the parameters
  std::vector<double> singular_values;  // of the column-normalized Jacobian, decreasing
  double condition_number = 0.0;
  double initial_cost = 0.0, final_cost = 0.0;  // Ceres: 1/2 sum r^2
  int iterations = 0;
  int residuals = 0;
  int model_evaluations = 0;
  // chi-square (log-spectral: sum r^2; Whittle: the deviance 2 x cost) per degree
  // of freedom, chi_square_dof = residuals - effective_parameters: about 1 for a
  // correct model and noise model.
  double reduced_chi_square = 0.0;
  // tr(H R): the hat matrix H = J (J^T J)^-1 J^T times the residual correlation R
  // of the covariance (window and channels), i.e. tr(bread x meat). The expected
  // sum of squared fitted residuals is residuals - tr(H R); it is the number of
  // parameters for independent residuals and larger for correlated ones (the fit
  // absorbs the correlated part of the noise). The parameter count if the
  // covariance failed.
  double effective_parameters = 0.0;
  double chi_square_dof = 0.0;              // residuals - effective_parameters
  std::vector<double> channel_correlation;  // per run (mean over channel pairs)
  bool converged = false;
  bool covariance_ok = false;
  std::string termination;  // Ceres' termination type and message
  std::vector<std::string> warnings;
  std::vector<ChannelFit> channels;
  double wall_time_s = 0.0;
  std::string ceres_full_report;

  std::string BriefReport() const;
  std::string FullReport() const;
};

// Validates (throws UserError naming the parameter's `where` for a key that is not
// a real parameter of the schema, bounds outside its range, initial outside the
// bounds; and for runs without channels or frequencies, non-positive measured
// PSDs, an unknown output), fits, and computes the covariance. A model failure at
// the initial values is a UserError (the fit cannot start).
IdentifySummary Identify(const SpectralModel& model, const std::vector<FitRun>& runs,
                         const std::vector<FitParameter>& parameters,
                         const IdentifyOptions& options);

}  // namespace railopt::identify
