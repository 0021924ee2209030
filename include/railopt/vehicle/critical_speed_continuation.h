// The critical speed by continuation of eigenvalues in speed: the modes are
// followed with a complex inverse iteration seeded by the previous eigenvector,
// and the crossing of the real part through zero is found by a safeguarded
// Newton iteration on it, with the eigenvalue's derivative with respect to
// speed from its left and right eigenvectors,
//   d(lambda)/dv = y^H (dA/dv) x / (y^H x),   dA/dv = -A1 / v^2 + A2
// (A(v) = A0 + A1 / v + A2 v, StateMatrixOfSpeed: exact, so the derivative is
// analytic). A few full eigenvalue solves pick the modes and check the answer;
// when a check fails the bracket scan and Brent search of eigen_analysis.h
// decide (docs/vehicle.md, "Critical speed").
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include <railopt/vehicle/eigen_analysis.h>

namespace railopt::vehicle {

// One eigenvalue of A(v) with its right (x) and left (y^H A = lambda y^H)
// eigenvectors, unit norm, and d(lambda)/dv.
struct TrackedEigenvalue {
  double speed_in_per_s = 0.0;
  std::complex<double> lambda;
  Eigen::VectorXcd right, left;
  std::complex<double> dlambda_dv;  // 1/s per in/s
};

// Solves (A - sigma I) z = b and (A - sigma I)^H w = c for a state matrix
// whose first kDof rows are [0 I 0] (x' = v: StateMatrix's layout), by
// eliminating those rows exactly: with z = [p; q; r] (positions, velocities,
// actuator states), q = b1 + sigma p and
//   [ax + sigma av - sigma^2 I, axi; cx + sigma cv, cxi - sigma I] [p; r]
//     = [b2 - (av - sigma I) b1; b3 - cv b1],
// an LU of order kDof + (actuator states) instead of 2 kDof + (actuator
// states), about 6x fewer operations; the adjoint solve uses the same LU.
class ShiftedStateSolver {
 public:
  // False (and nothing factored) when `a` does not have the layout.
  bool Factor(const Eigen::MatrixXd& a, std::complex<double> sigma);
  Eigen::VectorXcd Solve(const Eigen::VectorXcd& b) const;
  Eigen::VectorXcd SolveAdjoint(const Eigen::VectorXcd& c) const;

 private:
  bool FactorInPlace(Eigen::MatrixXcd s);
  Eigen::VectorXcd LuSolve(Eigen::VectorXcd r) const;         // S^-1 r
  Eigen::VectorXcd LuSolveAdjoint(Eigen::VectorXcd r) const;  // S^-H r
  std::complex<double> sigma_;
  Eigen::MatrixXcd av_;  // the velocity columns of the middle and bottom rows
  Eigen::MatrixXcd lu_;  // P S = L U, L unit lower, in place
  std::vector<Eigen::Index> pivots_;
};

// Follows eigenvalues of A(v) from speed to speed at the cost of one reduced
// complex LU (ShiftedStateSolver) of A(v) - sigma I per speed, sigma the
// first-order prediction (a second one at the Rayleigh quotient when the
// inverse iteration is slow), instead of a full eigenvalue solve.
class EigenvalueTracker {
 public:
  explicit EigenvalueTracker(const StateMatrixOfSpeed& a_of_v) : a_of_v_(a_of_v) {}
  // The eigenvalue of A(v) nearest `lambda` (an eigenvalue from a full solve):
  // its vectors by inverse iteration. False when the iteration does not converge.
  bool Seed(double speed_in_per_s, std::complex<double> lambda, TrackedEigenvalue* out);
  // The same for a second eigenvalue of a nearly equal pair, kept apart from
  // the first (`deflated`, at the same speed) by an oblique projection.
  bool SeedDeflated(double speed_in_per_s, std::complex<double> lambda,
                    const TrackedEigenvalue& deflated, TrackedEigenvalue* out);
  // The same eigenvalue at another speed, from `from`. False when the inverse
  // iteration does not converge there, or converges to an eigenvalue farther
  // from the prediction than half the predicted change (another mode: the
  // caller shortens the step).
  // With `deflated` (the other of a pair, already at speed_in_per_s, or null)
  // the iteration is kept apart from it.
  bool Follow(const TrackedEigenvalue& from, double speed_in_per_s,
              const TrackedEigenvalue* deflated, TrackedEigenvalue* out);
  int factorizations() const { return factorizations_; }

 private:
  bool SeedNear(double speed, std::complex<double> lambda, const TrackedEigenvalue* deflated,
                TrackedEigenvalue* out);
  // Inverse iteration at shift sigma (then Rayleigh quotient iteration) until
  // the Rayleigh quotient changes by at most `tolerance` (1/s).
  bool Refine(double speed, std::complex<double> sigma, double tolerance,
              const TrackedEigenvalue* deflated, TrackedEigenvalue* mode);
  const StateMatrixOfSpeed& a_of_v_;
  ShiftedStateSolver solver_;
  int factorizations_ = 0;
};

// Lowest speed with a positive spectral abscissa in [v_min, v_max] (options),
// by continuation: full eigenvalue solves at v_min and v_max; the rightmost
// eigenvalue at v_max (when unstable there) followed down to its crossing and
// the two rightmost at v_min (the least-damped pair, the second kept apart
// from the first by deflation) followed up to it, by safeguarded Newton steps
// on the real part; the lowest crossing is checked by
// a full solve at its stable end (the spectral abscissa <= 0 there: no other
// mode crossed below it and stays unstable) and re-seeded from the mode that
// is unstable there when the check fails (twice at most). The result is the
// unstable end of a bracket [stable, unstable] of width options.tolerance_mph,
// as the scan's, and says how it was found; any failed check falls back to
// FindCriticalSpeedOfAbscissa (result.fallback_reason says why).
CriticalSpeedResult FindCriticalSpeedByContinuation(const StateMatrixOfSpeed& a_of_v,
                                                    const CriticalSpeedOptions& options);

}  // namespace railopt::vehicle
