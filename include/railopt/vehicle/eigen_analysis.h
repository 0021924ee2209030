// Eigen analysis of the closed-loop lateral vehicle: state matrix, modal
// frequencies and damping ratios (the data of Figure 2.4.2), stability, and
// the critical speed by bracket and bisection.
#pragma once

#include <array>
#include <complex>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <railopt/vehicle/active_control.h>
#include <railopt/vehicle/lateral_model.h>

namespace railopt::vehicle {

// First-order state matrix of M x'' + C x' + K x = D f0 with the feedback
// `gains` through a rational `actuator`: z = [x; x'; actuator states of each
// used channel]. Dimension 30 + (used channels) * actuator.num_states().
// The actuator must be rational (checked).
Eigen::MatrixXd StateMatrix(const LateralMatrices& m, const ControlGains& gains,
                            const Actuator& actuator);

// The closed loop in first-order form with its input and force outputs:
//   z' = a z + b q,   q = generalized track force on the 15 DOFs
//   (q(jw) = (BK + jw BC - w^2 BM) u(jw), lbf / lbf-in),
//   f0 = force z + force_acc x''   (actuator output of every channel, lbf).
// a is StateMatrix(); b carries the track force into x'' and, through the
// acceleration feedback, into the actuator states.
// A stroke-coupled actuator (Actuator::Kind::kPneumatic) adds what its stroke's
// track part su u feeds directly (the matrices below are empty otherwise):
//   z' += input_u[0] u + input_u[1] u',   f0 += force_u u,
// and its monitored valve outputs v = extra z + extra_acc x'' + extra_u u
// (rows in ValveOutput order, active_control.h).
struct ClosedLoop {
  Eigen::MatrixXd a;          // n x n
  Eigen::MatrixXd b;          // n x kDof
  Eigen::MatrixXd force;      // kChannels x n
  Eigen::MatrixXd force_acc;  // kChannels x kDof
  bool stroke_coupled = false;
  std::array<Eigen::MatrixXd, 2> input_u;     // n x kTrackInputs each
  Eigen::MatrixXd force_u;                    // kChannels x kTrackInputs
  Eigen::MatrixXd extra, extra_acc, extra_u;  // kNumValveOutputs x (n, kDof, kTrackInputs)
  // The actuators' pressure states' flow columns (n x 2, a column per truck,
  // StrokeCoupledRealization::b_flow): where the pneumatic car's statistical
  // linearization injects into the loop it decomposed (modal_response.h).
  Eigen::MatrixXd gain_b;
  // Within each truck's actuator block: its pressure and spool states
  // (StrokeCoupledRealization).
  int pressure_state = 0;
  int spool_state = -1;
  // A command noise nu_k on lateral channel k (k = 0, 1: the trucks), added to
  // the command where the acceleration feedback Km x'' enters it (the
  // accelerometer's noise times C_a): z' += noise_b nu, f0 += noise_force nu,
  // valve outputs += noise_extra nu (zero columns for an unused channel).
  Eigen::MatrixXd noise_b;      // n x 2
  Eigen::MatrixXd noise_force;  // kChannels x 2
  Eigen::MatrixXd noise_extra;  // kNumValveOutputs x 2 (stroke-coupled only)
};
ClosedLoop BuildClosedLoop(const LateralMatrices& m, const ControlGains& gains,
                           const Actuator& actuator);

// The state matrix as a function of speed, A(v) = a_fixed + a_inv_v / v + a_v v
// (exact: only the creep damping ~ 1/v and the gyroscopic terms ~ v depend on
// the speed, and the local controller's gains do not). For the critical-speed
// search: one assembly per design instead of one per speed.
class StateMatrixOfSpeed {
 public:
  // `reference` assembled at any speed; gains and rational actuator as in StateMatrix.
  StateMatrixOfSpeed(const LateralMatrices& reference, const ControlGains& gains,
                     const Actuator& actuator);
  // speed in in/s, > 0.
  Eigen::MatrixXd At(double speed_in_per_s) const;
  // dA/dv = -a_inv_v / v^2 + a_v (1/s per in/s), analytic.
  Eigen::MatrixXd DerivativeAt(double speed_in_per_s) const;

 private:
  Eigen::MatrixXd a_fixed_, a_inv_v_, a_v_;
};

// Largest real part of the eigenvalues of `a` (1/s): eigenvalues only, by the
// fast Hessenberg QR of real_eigenvalues.h (Eigen::EigenSolver as fallback).
double SpectralAbscissa(const Eigen::MatrixXd& a);

struct Mode {
  std::complex<double> eigenvalue;  // 1/s, Im > 0
  double natural_frequency_hz = 0;  // |lambda| / (2 pi)
  double damped_frequency_hz = 0;   // Im(lambda) / (2 pi)
  double damping_ratio = 0;         // -Re(lambda) / |lambda|
  int dominant_dof = 0;             // the DOF with the largest kinetic energy share
  double dominant_share = 0;        // that share, 0..1
};

// Oscillatory modes (complex pairs, one of each) with natural frequency below
// `f_max_hz`, sorted by natural frequency. Overdamped (real) modes are not
// listed. Kinetic energy shares are M_ii |x_i|^2 / sum over the 15 DOFs.
// nullopt when the eigensolver fails (a state matrix with huge or non-finite
// entries at an extreme design): the caller reports a failed evaluation.
std::optional<std::vector<Mode>> OscillatoryModes(const LateralMatrices& m,
                                                  const ControlGains& gains,
                                                  const Actuator& actuator, double f_max_hz);

// How the critical speed is searched: by continuation of the eigenvalues in
// speed (critical_speed_continuation.h; the scan decides when its checks
// fail), or by the bracket scan and Brent search alone.
enum class CriticalSpeedMethod { kContinuation, kScan };

struct CriticalSpeedOptions {
  double v_min_mph = 10.0;      // lowest speed examined, > 0
  double v_max_mph = 1000.0;    // highest speed examined, > v_min
  double growth = 1.25;         // bracketing factor between scanned speeds, > 1: an
                                // instability window narrower than this ratio can be missed
  double tolerance_mph = 0.05;  // bisection stops at this bracket width, > 0
  CriticalSpeedMethod method = CriticalSpeedMethod::kContinuation;
  bool IsValid(std::string* error) const;
};

struct CriticalSpeedResult {
  bool found = false;            // an unstable speed exists in [v_min, v_max]
  bool unstable_at_min = false;  // already unstable at v_min (speed = v_min)
  double speed_mph = 0.0;        // lowest speed at which the system is unstable
  int evaluations = 0;           // full eigenvalue computations used
  // Continuation only: complex LU factorizations of the eigenvalue tracker, and
  // whether the answer is the continuation's (false: the scan's, after a failed
  // check of the continuation, `fallback_reason` says which; empty otherwise).
  int tracking_factorizations = 0;
  bool by_continuation = false;
  std::string fallback_reason;
};

// Lowest speed with a positive spectral abscissa: geometric scan from v_min
// (factor `growth`) until unstable, then Brent's method (inverse quadratic /
// secant steps safeguarded by bisection) on the spectral abscissa, which is
// continuous in speed, inside the last bracket [stable, unstable] until it is
// narrower than the tolerance; the result is its unstable end.
// `abscissa_at` returns the spectral abscissa (1/s) at a speed in in/s.
CriticalSpeedResult FindCriticalSpeedOfAbscissa(
    const std::function<double(double speed_in_per_s)>& abscissa_at,
    const CriticalSpeedOptions& options);
// The same with `matrix_at` returning the state matrix at a speed in in/s.
CriticalSpeedResult FindCriticalSpeed(
    const std::function<Eigen::MatrixXd(double speed_in_per_s)>& matrix_at,
    const CriticalSpeedOptions& options);

// Convenience: critical speed of a design with its gains and rational actuator,
// by options.method.
CriticalSpeedResult CriticalSpeed(const VehicleParameters& p, const ModelOptions& model_options,
                                  double cv, double ca, const Actuator& actuator,
                                  const CriticalSpeedOptions& options);

}  // namespace railopt::vehicle
