#include <railopt/vehicle/critical_speed_continuation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <railopt/core/deadline.h>
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/vehicle/real_eigenvalues.h>

namespace railopt::vehicle {
namespace {

using Cx = std::complex<double>;

// Complex products and quotients written out: std::complex's operators guard
// inf/nan through a library call per operation (without -ffast-math), which
// would dominate these small factorizations.
Cx MulWrittenOut(Cx a, Cx b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
Cx ConjMulWrittenOut(Cx a, Cx b) {  // conj(a) b
  return {a.real() * b.real() + a.imag() * b.imag(), a.real() * b.imag() - a.imag() * b.real()};
}
Cx InverseWrittenOut(Cx a) {
  const double inv = 1.0 / (a.real() * a.real() + a.imag() * a.imag());
  return {a.real() * inv, -a.imag() * inv};
}
double Abs1(Cx a) { return std::abs(a.real()) + std::abs(a.imag()); }

// The two-sided Rayleigh quotient's error is the product of the two vectors'
// errors: it is taken as converged when two successive inverse iterations
// change it by less than this fraction of |lambda| (~1e-9 1/s at the
// hunting mode's |lambda| ~ 30 1/s, far below the 1e-4 1/s that would move a
// crossing by a hundredth of the 0.05 mph tolerance at the slopes of
// ~0.01-0.05 1/s per mph seen on the thesis designs).
constexpr double kRayleighChange = 1e-8;
// Inverse iterations with one factorization, and factorizations per speed
// (the next ones at the last Rayleigh quotient: Rayleigh quotient iteration).
constexpr int kIterationsPerFactorization = 3;
constexpr int kFactorizationsPerSpeed = 4;
constexpr double kSlowContraction = 0.25;
// Largest speed ratio of one continuation step, most steps of one walk, and
// most halvings of a step whose mode was not recognized.
constexpr double kWalkGrowth = 2.0;
constexpr int kMaxWalkSteps = 40;
constexpr int kMaxHalvings = 4;
// Re-seeds from the unstable mode a failed check finds, before the scan decides.
constexpr int kMaxReseeds = 2;

// The eigenvalues of `a` by the eigenvalue-only solver (Eigen's when it does
// not converge), the ones of a pair with Im >= 0 only, rightmost first. False
// when neither gives finite eigenvalues.
bool RightmostEigenvalues(const Eigen::MatrixXd& a, std::vector<Cx>* rightmost) {
  Eigen::VectorXcd ev;
  if (!EigenvaluesOf(a, &ev) || !ev.allFinite()) return false;
  rightmost->clear();
  for (const Cx& lambda : ev)
    if (lambda.imag() >= 0.0) rightmost->push_back(lambda);
  std::sort(rightmost->begin(), rightmost->end(),
            [](const Cx& p, const Cx& q) { return p.real() > q.real(); });
  return !rightmost->empty();
}

// How closely the Rayleigh quotient must settle at a speed: tight near a
// crossing, where the real part decides; far from one, a fraction of the real
// part's distance to zero is enough to aim the next Newton step.
double RayleighTolerance(Cx predicted) {
  return std::max(kRayleighChange * std::abs(predicted), 1e-4 * std::abs(predicted.real()));
}

}  // namespace

bool ShiftedStateSolver::Factor(const Eigen::MatrixXd& a, Cx sigma) {
  const Eigen::Index n = a.rows(), d = kDof, m = n - 2 * d;
  if (m < 0 || !a.topLeftCorner(d, d).isZero(0.0) || !a.block(0, d, d, d).isIdentity(0.0) ||
      !a.topRightCorner(d, m).isZero(0.0))
    return false;
  sigma_ = sigma;
  av_ = a.block(d, d, n - d, d).cast<Cx>();
  // S = [ax + sigma av - sigma^2 I, axi; cx + sigma cv, cxi - sigma I]
  Eigen::MatrixXcd s(n - d, n - d);
  s.leftCols(d) = a.block(d, 0, n - d, d).cast<Cx>() + sigma * av_;
  s.rightCols(m) = a.block(d, 2 * d, n - d, m).cast<Cx>();
  s.diagonal().head(d).array() -= sigma * sigma;
  s.diagonal().tail(m).array() -= sigma;
  return FactorInPlace(std::move(s));
}

bool ShiftedStateSolver::FactorInPlace(Eigen::MatrixXcd s) {
  // Gaussian elimination with partial pivoting on |re| + |im| (LAPACK's
  // zgetf2 choice, without its hypot): P S = L U in place.
  const Eigen::Index m = s.rows();
  pivots_.resize(static_cast<size_t>(m));
  double largest = 0.0;
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < m; ++i) largest = std::max(largest, Abs1(s(i, j)));
  const double small = std::numeric_limits<double>::epsilon() * largest;
  for (Eigen::Index k = 0; k < m; ++k) {
    Eigen::Index p = k;
    for (Eigen::Index i = k + 1; i < m; ++i)
      if (Abs1(s(i, k)) > Abs1(s(p, k))) p = i;
    pivots_[static_cast<size_t>(k)] = p;
    if (p != k) s.row(p).swap(s.row(k));
    // Only an exactly zero pivot (sigma on an eigenvalue to the last bit) is
    // replaced by a tiny one: inverse iteration wants the near-singular solve,
    // and the Rayleigh quotient of Refine assumes the solve is exact otherwise.
    if (s(k, k) == Cx(0.0, 0.0)) s(k, k) = Cx(small > 0.0 ? small : 1e-300, 0.0);
    const Cx inv = InverseWrittenOut(s(k, k));
    for (Eigen::Index i = k + 1; i < m; ++i) s(i, k) = MulWrittenOut(s(i, k), inv);
    for (Eigen::Index j = k + 1; j < m; ++j) {
      const Cx f = s(k, j);
      Cx* col = &s(0, j);
      const Cx* l = &s(0, k);
      for (Eigen::Index i = k + 1; i < m; ++i) col[i] -= MulWrittenOut(l[i], f);
    }
  }
  lu_ = std::move(s);
  return lu_.allFinite();
}

Eigen::VectorXcd ShiftedStateSolver::LuSolve(Eigen::VectorXcd r) const {
  const Eigen::Index m = lu_.rows();
  for (Eigen::Index k = 0; k < m; ++k) std::swap(r(k), r(pivots_[static_cast<size_t>(k)]));
  for (Eigen::Index j = 0; j < m; ++j)  // L (unit diagonal), by columns
    for (Eigen::Index i = j + 1; i < m; ++i) r(i) -= MulWrittenOut(lu_(i, j), r(j));
  for (Eigen::Index j = m - 1; j >= 0; --j) {  // U, by columns
    r(j) = MulWrittenOut(r(j), InverseWrittenOut(lu_(j, j)));
    for (Eigen::Index i = 0; i < j; ++i) r(i) -= MulWrittenOut(lu_(i, j), r(j));
  }
  return r;
}

Eigen::VectorXcd ShiftedStateSolver::LuSolveAdjoint(Eigen::VectorXcd r) const {
  // S^H = U^H L^H P: U^H (lower) forward, L^H (unit upper) back, then P^T.
  const Eigen::Index m = lu_.rows();
  for (Eigen::Index i = 0; i < m; ++i) {
    Cx sum = r(i);
    for (Eigen::Index k = 0; k < i; ++k) sum -= ConjMulWrittenOut(lu_(k, i), r(k));
    r(i) = MulWrittenOut(sum, InverseWrittenOut(std::conj(lu_(i, i))));
  }
  for (Eigen::Index i = m - 1; i >= 0; --i) {
    Cx sum = r(i);
    for (Eigen::Index k = i + 1; k < m; ++k) sum -= ConjMulWrittenOut(lu_(k, i), r(k));
    r(i) = sum;
  }
  for (Eigen::Index k = m - 1; k >= 0; --k) std::swap(r(k), r(pivots_[static_cast<size_t>(k)]));
  return r;
}

Eigen::VectorXcd ShiftedStateSolver::Solve(const Eigen::VectorXcd& b) const {
  const Eigen::Index d = kDof, n = b.size();
  // [b2; b3] - [av; cv] b1 + sigma [b1; 0]
  Eigen::VectorXcd rhs = b.tail(n - d) - av_ * b.head(d);
  rhs.head(d) += sigma_ * b.head(d);
  const Eigen::VectorXcd pr = LuSolve(std::move(rhs));
  Eigen::VectorXcd z(n);
  z.head(d) = pr.head(d);
  z.segment(d, d) = b.head(d) + sigma_ * pr.head(d);
  z.tail(n - 2 * d) = pr.tail(n - 2 * d);
  return z;
}

Eigen::VectorXcd ShiftedStateSolver::SolveAdjoint(const Eigen::VectorXcd& c) const {
  const Eigen::Index d = kDof, n = c.size();
  // S^H [w2; w3] = [c1 + conj(sigma) c2; c3], w1 = c2 - (av^H - conj(sigma)) w2 - cv^H w3.
  Eigen::VectorXcd rhs(n - d);
  rhs.head(d) = c.head(d) + std::conj(sigma_) * c.segment(d, d);
  rhs.tail(n - 2 * d) = c.tail(n - 2 * d);
  const Eigen::VectorXcd w23 = LuSolveAdjoint(std::move(rhs));
  Eigen::VectorXcd w(n);
  w.head(d) = c.segment(d, d) - av_.adjoint() * w23 + std::conj(sigma_) * w23.head(d);
  w.tail(n - d) = w23;
  return w;
}

bool EigenvalueTracker::Refine(double speed, Cx sigma, double tolerance,
                               const TrackedEigenvalue* deflated, TrackedEigenvalue* mode) {
  const Eigen::MatrixXd a = a_of_v_.At(speed);
  Eigen::VectorXcd& x = mode->right;
  Eigen::VectorXcd& y = mode->left;
  Cx previous = sigma;
  for (int f = 0; f < kFactorizationsPerSpeed; ++f) {
    if (!solver_.Factor(a, sigma)) return false;
    ++factorizations_;
    double last_change = std::numeric_limits<double>::infinity();
    for (int it = 0; it < kIterationsPerFactorization; ++it) {
      if (deflated != nullptr) {
        // The oblique projector I - x_d y_d^H / (y_d^H x_d) commutes with A:
        // x (and y, by its adjoint) stays away from the deflated eigenvalue.
        const Cx yx_d = deflated->left.dot(deflated->right);
        x -= deflated->right * (deflated->left.dot(x) / yx_d);
        y -= deflated->left * (deflated->right.dot(y) / std::conj(yx_d));
      }
      // x' = (A - sigma I)^-1 x gives A x' = x + sigma x' without a product by A:
      // the two-sided Rayleigh quotient is sigma + y'^H x / y'^H x'.
      const Eigen::VectorXcd x_next = solver_.Solve(x);
      const Eigen::VectorXcd y_next = solver_.SolveAdjoint(y);
      const Cx yx_next = y_next.dot(x_next);  // y'^H x'
      if (!x_next.allFinite() || !y_next.allFinite() || std::abs(yx_next) == 0.0) return false;
      mode->lambda = sigma + y_next.dot(x) / yx_next;
      x = x_next.normalized();
      y = y_next.normalized();
      // The changes contract by q per iteration: the error left is about
      // change q / (1 - q). A slow contraction (another eigenvalue nearly as
      // close to sigma) moves the shift to the Rayleigh quotient instead.
      const double change = std::abs(mode->lambda - previous);
      const double q = change / last_change;
      if (change <= tolerance && (q < 0.5 ? change * q / (1.0 - q) : change) <= tolerance) {
        mode->speed_in_per_s = speed;
        mode->dlambda_dv = y.dot(a_of_v_.DerivativeAt(speed).cast<Cx>() * x) / y.dot(x);
        return std::isfinite(mode->dlambda_dv.real());
      }
      previous = mode->lambda;
      last_change = change;
      if (it > 0 && q > kSlowContraction) break;
    }
    sigma = mode->lambda;
  }
  return false;
}

bool EigenvalueTracker::Seed(double speed, Cx lambda, TrackedEigenvalue* out) {
  return SeedNear(speed, lambda, nullptr, out);
}

bool EigenvalueTracker::SeedDeflated(double speed, Cx lambda, const TrackedEigenvalue& deflated,
                                     TrackedEigenvalue* out) {
  return SeedNear(speed, lambda, &deflated, out);
}

bool EigenvalueTracker::SeedNear(double speed, Cx lambda, const TrackedEigenvalue* deflated,
                                 TrackedEigenvalue* out) {
  const Eigen::Index n = a_of_v_.At(speed).rows();
  // Any start with components along every eigenvector; a shift a little off
  // the eigenvalue keeps the factorization nonsingular.
  out->right = Eigen::VectorXcd::LinSpaced(n, 1.0, 2.0);
  out->left = Eigen::VectorXcd::LinSpaced(n, 2.0, 1.0);
  const Cx sigma = lambda + 1e-8 * (1.0 + std::abs(lambda)) * Cx(1.0, 1.0);
  return Refine(speed, sigma, kRayleighChange * std::abs(lambda), deflated, out);
}

bool EigenvalueTracker::Follow(const TrackedEigenvalue& from, double speed,
                               const TrackedEigenvalue* deflated, TrackedEigenvalue* out) {
  *out = from;
  const Cx predicted = from.lambda + from.dlambda_dv * (speed - from.speed_in_per_s);
  if (!Refine(speed, predicted, RayleighTolerance(predicted), deflated, out)) return false;
  const double change = std::abs(predicted - from.lambda);
  return std::abs(out->lambda - predicted) <= change + 1e-9 * std::abs(predicted);
}

namespace {

enum class Walk { kCrossing, kNoCrossing, kFailed };

// What a walk follows: one mode, or a pair of nearly equal eigenvalues (the
// front and rear trucks' modes), the sibling kept apart from the lead by
// deflation (EigenvalueTracker::Follow); the lead is the one with the larger
// real part, whose crossing the walk looks for.
struct WalkedModes {
  TrackedEigenvalue lead, sibling;
  bool pair = false;
};

// The next speed of a walk toward Re lambda = 0: Newton's step in u = 1/v
// (the kinematic modes' real parts are nearer linear in 1/v than in v),
// kept inside a known bracket [stable, unstable] (its midpoint otherwise), or
// without one within kWalkGrowth of v and short of `limit`, in the walk's
// direction.
double NextSpeed(const TrackedEigenvalue& m, double stable, double unstable, double limit) {
  const double v = m.speed_in_per_s, f = m.lambda.real(), s = m.dlambda_dv.real();
  double target = std::numeric_limits<double>::quiet_NaN();
  if (s != 0.0) {
    const double u = 1.0 / v + f / (v * v * s);
    if (u > 0.0) target = 1.0 / u;
  }
  if (std::isfinite(stable) && std::isfinite(unstable)) {
    const double lo = std::min(stable, unstable), hi = std::max(stable, unstable);
    return target > lo && target < hi ? target : 0.5 * (lo + hi);
  }
  if (limit > v) {  // up from a stable speed
    if (!(target > v)) target = limit;
    return std::min({target, v * kWalkGrowth, limit});
  }
  if (!(target < v)) target = limit;  // down from an unstable speed
  return std::max({target, v / kWalkGrowth, limit});
}

double PredictedRealPart(const TrackedEigenvalue& m, double speed) {
  return m.lambda.real() + m.dlambda_dv.real() * (speed - m.speed_in_per_s);
}

// The modes at `speed`, the lead first. False when the tracker loses one.
bool FollowModes(EigenvalueTracker* tracker, const WalkedModes& from, double speed,
                 WalkedModes* to) {
  to->pair = from.pair;
  if (!tracker->Follow(from.lead, speed, nullptr, &to->lead)) return false;
  if (!from.pair) return true;
  if (!tracker->Follow(from.sibling, speed, &to->lead, &to->sibling)) return false;
  if (to->sibling.lambda.real() > to->lead.lambda.real()) std::swap(to->lead, to->sibling);
  return true;
}

// Follows `modes` to *next, halving the step (geometrically) while the
// tracker does not recognize a mode there, or while the first-order
// prediction puts a real part on the other side of zero and the eigenvalues
// found do not (a step that may have crossed an instability window and left
// it again); *next is the speed reached.
bool FollowWithHalving(EigenvalueTracker* tracker, const WalkedModes& modes, double* next,
                       WalkedModes* moved) {
  const bool unstable = modes.lead.lambda.real() > 0.0;
  for (int halving = 0; halving <= kMaxHalvings; ++halving) {
    double predicted = PredictedRealPart(modes.lead, *next);
    if (modes.pair) predicted = std::max(predicted, PredictedRealPart(modes.sibling, *next));
    const bool predicted_flip = (predicted > 0.0) != unstable;
    if (FollowModes(tracker, modes, *next, moved)) {
      const bool flipped = (moved->lead.lambda.real() > 0.0) != unstable;
      if (flipped || !predicted_flip || halving == kMaxHalvings) return true;
    }
    *next = std::sqrt(modes.lead.speed_in_per_s * *next);
  }
  return false;
}

// Follows `modes` from their speed toward `limit` until the lead's real part
// changes sign, then to the crossing by Newton's method (NextSpeed) until a
// step is below `step_tol`: *crossing is the last Newton iterate and *at the
// lead there (before that step). kNoCrossing when `limit` is reached first.
Walk WalkToCrossing(EigenvalueTracker* tracker, WalkedModes modes, double limit, double step_tol,
                    double* crossing, TrackedEigenvalue* at) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double stable = nan, unstable = nan;
  (modes.lead.lambda.real() > 0.0 ? unstable : stable) = modes.lead.speed_in_per_s;
  for (int step = 0; step < kMaxWalkSteps; ++step) {
    core::CheckDeadline();
    const TrackedEigenvalue& lead = modes.lead;
    const double v = lead.speed_in_per_s;
    double next = NextSpeed(lead, stable, unstable, limit);
    if (std::abs(next - v) <= step_tol && lead.dlambda_dv.real() > 0.0) {
      *crossing = next;
      *at = lead;
      return Walk::kCrossing;
    }
    if (next == v)
      return v == limit && lead.lambda.real() <= 0.0 ? Walk::kNoCrossing : Walk::kFailed;
    WalkedModes moved;
    if (!FollowWithHalving(tracker, modes, &next, &moved)) return Walk::kFailed;
    modes = moved;
    (modes.lead.lambda.real() > 0.0 ? unstable : stable) = next;
  }
  return Walk::kFailed;
}

// The search of FindCriticalSpeedByContinuation, speeds in in/s.
class ContinuationSearch {
 public:
  ContinuationSearch(const StateMatrixOfSpeed& a_of_v, const CriticalSpeedOptions& o)
      : a_of_v_(a_of_v), o_(o), tracker_(a_of_v) {}
  CriticalSpeedResult Run();

 private:
  bool FullSolve(double v, std::vector<Cx>* rightmost);
  CriticalSpeedResult Fallback(const std::string& why);
  CriticalSpeedResult Finish(bool found, double v);
  // Checks the crossing at *crossing of *mode: stable (a full solve) at its
  // lower end, *mode unstable at its upper end. On a failed lower check,
  // re-seeds from the mode unstable there and walks it down to a new crossing.
  bool Check(double* crossing, TrackedEigenvalue* mode, std::string* why);

  const StateMatrixOfSpeed& a_of_v_;
  const CriticalSpeedOptions& o_;
  EigenvalueTracker tracker_;
  int evaluations_ = 0;
  const double mph_ = units::kInPerSecPerMph;
  double v_min_ = o_.v_min_mph * mph_, v_max_ = o_.v_max_mph * mph_;
  double tol_ = o_.tolerance_mph * mph_;
};

bool ContinuationSearch::FullSolve(double v, std::vector<Cx>* rightmost) {
  core::CheckDeadline();
  ++evaluations_;
  return RightmostEigenvalues(a_of_v_.At(v), rightmost);
}

CriticalSpeedResult ContinuationSearch::Fallback(const std::string& why) {
  CriticalSpeedResult r =
      FindCriticalSpeedOfAbscissa([&](double v) { return SpectralAbscissa(a_of_v_.At(v)); }, o_);
  r.evaluations += evaluations_;
  r.tracking_factorizations = tracker_.factorizations();
  r.fallback_reason = why;
  return r;
}

CriticalSpeedResult ContinuationSearch::Finish(bool found, double v) {
  CriticalSpeedResult r;
  r.found = found;
  // The range's ends as given (v / mph_ may round off them).
  r.speed_mph = !found ? 0.0 : v == v_min_ ? o_.v_min_mph : v == v_max_ ? o_.v_max_mph : v / mph_;
  r.evaluations = evaluations_;
  r.tracking_factorizations = tracker_.factorizations();
  r.by_continuation = true;
  return r;
}

bool ContinuationSearch::Check(double* crossing, TrackedEigenvalue* mode, std::string* why) {
  for (int reseed = 0; reseed <= kMaxReseeds; ++reseed) {
    const double hi = std::min(*crossing + 0.5 * tol_, v_max_);
    const double lo = std::max(hi - tol_, v_min_);
    TrackedEigenvalue at_hi;
    if (!tracker_.Follow(*mode, hi, nullptr, &at_hi) || !(at_hi.lambda.real() > 0.0)) {
      *why = "the tracked mode is not unstable just above its crossing";
      return false;
    }
    std::vector<Cx> rightmost;
    if (lo > v_min_ && !FullSolve(lo, &rightmost)) {
      *why = "the eigenvalues below the crossing could not be computed";
      return false;
    }
    if (lo == v_min_ || rightmost[0].real() <= 0.0) {
      *crossing = hi;  // the unstable end of [lo, hi]
      return true;
    }
    // Another mode is unstable below the crossing: follow it down.
    WalkedModes seeded;
    if (!tracker_.Seed(lo, rightmost[0], &seeded.lead) ||
        WalkToCrossing(&tracker_, seeded, v_min_, tol_ / 16.0, crossing, mode) != Walk::kCrossing) {
      *why = "the mode unstable below the tracked crossing could not be followed";
      return false;
    }
  }
  *why = "the crossing did not check after re-seeding";
  return false;
}

CriticalSpeedResult ContinuationSearch::Run() {
  std::vector<Cx> at_min, at_max;
  if (!FullSolve(v_min_, &at_min)) return Fallback("no eigenvalues at v_min");
  if (at_min[0].real() > 0.0) {
    CriticalSpeedResult r = Finish(true, v_min_);
    r.unstable_at_min = true;
    return r;
  }
  if (!FullSolve(v_max_, &at_max)) return Fallback("no eigenvalues at v_max");
  // The mode unstable at v_max, down to its crossing; then the least-damped
  // modes at v_min, up to that crossing (a lower one of their own wins).
  bool found = false;
  double crossing = v_max_;
  TrackedEigenvalue mode;
  const double step_tol = tol_ / 16.0;
  if (at_max[0].real() > 0.0) {
    WalkedModes seeded;
    if (!tracker_.Seed(v_max_, at_max[0], &seeded.lead) ||
        WalkToCrossing(&tracker_, seeded, v_min_, step_tol, &crossing, &mode) != Walk::kCrossing)
      return Fallback("the mode unstable at v_max could not be followed to its crossing");
    found = true;
  }
  // The least-damped pair at v_min (either of the trucks' kinematic modes may
  // cross first: the printed-f33 Table 2.4.1 car's window at 53.7 mph is the
  // second one's at 10 mph).
  WalkedModes least_damped;
  least_damped.pair = at_min.size() > 1;
  if (!tracker_.Seed(v_min_, at_min[0], &least_damped.lead) ||
      (least_damped.pair &&
       !tracker_.SeedDeflated(v_min_, at_min[1], least_damped.lead, &least_damped.sibling)))
    return Fallback("no eigenvectors at v_min");
  double lower = crossing;
  TrackedEigenvalue lower_mode;
  const Walk up = WalkToCrossing(&tracker_, least_damped, crossing, step_tol, &lower, &lower_mode);
  if (up == Walk::kFailed) return Fallback("the least-damped modes could not be followed");
  if (up == Walk::kCrossing && lower < crossing) {
    crossing = lower;
    mode = lower_mode;
    found = true;
  }
  if (!found) return Finish(false, 0.0);
  std::string why;
  if (!Check(&crossing, &mode, &why)) return Fallback(why);
  return Finish(true, crossing);
}

}  // namespace

CriticalSpeedResult FindCriticalSpeedByContinuation(const StateMatrixOfSpeed& a_of_v,
                                                    const CriticalSpeedOptions& o) {
  std::string why;
  RAILOPT_CHECK(o.IsValid(&why), why);
  return ContinuationSearch(a_of_v, o).Run();
}

}  // namespace railopt::vehicle
