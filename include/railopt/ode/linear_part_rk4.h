// Fixed-step integrators for a system with a constant, possibly stiff, linear
// part and a few inputs that may depend on anything (docs/vehicle-time.md):
//
//   z' = A z + G w(t, z, p),   p' = d(t, z, p)
//
// z: the n linear states; w: r inputs (r << n), e.g. track and actuator forces;
// p: the nonlinear states (pressures), integrated explicitly.
//
//  * kLawsonRk4, the integrating-factor RK4 of Lawson (1967): with E = exp(A h/2)
//    and g_i = G w_i at the stages,
//      z2 = E (z + h/2 g1),  z3 = E z + h/2 g2,  z4 = E^2 z + h E g3,
//      z+ = E^2 z + h/6 (E^2 g1 + 2 E (g2 + g3) + g4),
//    and p by the classic stages. Exact for the linear part whatever its
//    eigenvalues (the creep modes), fourth order in the coupling.
//  * kRk4: the classic RK4 on the whole, the reference; stable only while
//    |lambda h| < 2.785 for every eigenvalue of A.
//
// A block-diagonal A (1x1 and 2x2 blocks: a real modal form, which the caller
// obtains by a similarity transform) is exponentiated and applied block by
// block, O(n) a product instead of O(n^2); any other A is used densely.
//
// The inputs depend on the state only through k output rows y = S z (k << n:
// strokes, rates, sensors), so the Lawson stages are formed in output space:
// with ez = E z, y2 = S E z + h/2 (S E G) w1, y3 = S E z + h/2 (S G) w2,
// y4 = S E^2 z + h (S E G) w3, and the step
// z+ = E^2 z + h/6 E^2 G w1 + h/3 E G (w2 + w3) + h/6 G w4: the same scheme
// (equal up to rounding), without the three stage states of n values each.
//
// The system provides
//   void Inputs(long half_step, const Eigen::Ref<const Eigen::VectorXd>& y,
//               const Eigen::VectorXd& p, bool step_start, Eigen::VectorXd* w,
//               Eigen::VectorXd* dp);
// at time half_step * h / 2 (2 i at step i's start, 2 i + 1 at its middle) for
// the stage's outputs y = S z, and the observer
// bool observer(long i, const Eigen::VectorXd& z, const Eigen::VectorXd& p)
// is called at every step start i = 0..steps right after that step-start
// Inputs call (so the system's values of that call belong to the sample);
// returning false stops the run (Termination::kStoppedByObserver). A non-finite
// state stops it with kNonFinite. The stepping loop does not allocate.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <railopt/core/deadline.h>
#include <railopt/core/enum_names.h>
#include <railopt/ode/integration.h>

namespace railopt::ode {

enum class LinearPartMethod { kLawsonRk4, kRk4 };
// The names a study file gives them (vehicle-time's sim.integrator).
inline constexpr EnumName<LinearPartMethod> kLinearPartMethodNames[] = {
    {LinearPartMethod::kLawsonRk4, "exponential-rk4"}, {LinearPartMethod::kRk4, "rk4"}};
constexpr std::span<const EnumName<LinearPartMethod>> EnumNames(LinearPartMethod) {
  return kLinearPartMethodNames;
}

// The step's operators, built once and shared (const) by any number of runs.
class LinearPartRk4 {
 public:
  // a: n x n, g: n x r, rows S: k x n, step h > 0 (s).
  LinearPartRk4(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& rows,
                double h, LinearPartMethod method);
  double step() const { return h_; }
  LinearPartMethod method() const { return method_; }
  bool block_diagonal() const { return !blocks_.empty(); }

  template <class System, class Observer>
  IntegrationSummary Integrate(System& system, Eigen::VectorXd& z, Eigen::VectorXd& p, long steps,
                               Observer&& observer) const;

 private:
  enum Operator { kHalfStep = 0, kFullStep = 1, kMatrix = 2 };  // E, E^2, A
  // *out = op x (out and x distinct).
  void Apply(Operator op, const Eigen::VectorXd& x, Eigen::VectorXd* out) const;
  // op X, column by column.
  Eigen::MatrixXd ApplyToColumns(Operator op, const Eigen::MatrixXd& x) const;
  // Step i's start: the inputs at y = S z, the checks and the observer; false
  // when the run ends there (*s says why, or i == steps).
  template <class System, class Observer>
  bool StartStep(System& system, long i, long steps, const Eigen::Ref<const Eigen::VectorXd>& y,
                 const Eigen::VectorXd& z, const Eigen::VectorXd& p, Eigen::VectorXd* w,
                 Eigen::VectorXd* d1, Observer& observer, IntegrationSummary* s) const;
  template <class System, class Observer>
  IntegrationSummary IntegrateRk4(System& system, Eigen::VectorXd& z, Eigen::VectorXd& p,
                                  long steps, Observer&& observer) const;

  struct Block {
    int start = 0, size = 1;
    Eigen::Matrix2d op[3];  // E, E^2, A restricted to the block
  };
  Eigen::MatrixXd g_, rows_;
  // Lawson's stages in output space: [S; S E; S E^2] (3k x n), S E G and S G
  // (k x r), and [h/6 E^2 G, h/3 E G, h/6 G] (n x 3r) for the step.
  Eigen::MatrixXd stacked_rows_, rows_eg_, rows_g_, step_inputs_;
  Eigen::MatrixXd dense_[3];  // when A is not block diagonal
  std::vector<Block> blocks_;
  double h_;
  LinearPartMethod method_;
};

template <class System, class Observer>
bool LinearPartRk4::StartStep(System& system, long i, long steps,
                              const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::VectorXd& z,
                              const Eigen::VectorXd& p, Eigen::VectorXd* w, Eigen::VectorXd* d1,
                              Observer& observer, IntegrationSummary* s) const {
  system.Inputs(2 * i, y, p, true, w, d1);
  ++s->rhs_evaluations;
  ++s->samples;
  s->t_final = static_cast<double>(i) * h_;
  if (!z.allFinite() || !p.allFinite() || !w->allFinite()) {
    s->termination = Termination::kNonFinite;
    s->message = "non-finite state at t = " + std::to_string(s->t_final) + " s";
    return false;
  }
  if (!observer(i, z, p)) {
    s->termination = Termination::kStoppedByObserver;
    return false;
  }
  return i != steps;
}

template <class System, class Observer>
IntegrationSummary LinearPartRk4::Integrate(System& system, Eigen::VectorXd& z, Eigen::VectorXd& p,
                                            long steps, Observer&& observer) const {
  if (method_ == LinearPartMethod::kRk4) return IntegrateRk4(system, z, p, steps, observer);
  IntegrationSummary s;
  s.min_step = s.max_step = h_;
  const long r = g_.cols(), n = z.size(), m = p.size(), k = rows_.rows();
  Eigen::VectorXd w1(r), w2(r), w3(r), w4(r), stacked(3 * k), y(k), e2z(n), all(3 * r);
  Eigen::VectorXd d1(m), d2(m), d3(m), d4(m), ps(m);
  const double h = h_;
  for (long i = 0;; ++i) {
    core::CheckDeadline();
    stacked.noalias() = stacked_rows_ * z;  // S z, S E z, S E^2 z
    if (!StartStep(system, i, steps, stacked.head(k), z, p, &w1, &d1, observer, &s)) return s;
    y = stacked.segment(k, k);
    y.noalias() += (0.5 * h) * rows_eg_ * w1;
    ps = p + (0.5 * h) * d1;
    system.Inputs(2 * i + 1, y, ps, false, &w2, &d2);
    y = stacked.segment(k, k);
    y.noalias() += (0.5 * h) * rows_g_ * w2;
    ps = p + (0.5 * h) * d2;
    system.Inputs(2 * i + 1, y, ps, false, &w3, &d3);
    y = stacked.tail(k);
    y.noalias() += h * rows_eg_ * w3;
    ps = p + h * d3;
    system.Inputs(2 * i + 2, y, ps, false, &w4, &d4);
    Apply(kFullStep, z, &e2z);
    all << w1, w2 + w3, w4;
    z = e2z;
    z.noalias() += step_inputs_ * all;
    p += (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    s.rhs_evaluations += 3;
    ++s.accepted_steps;
  }
}

// The classic RK4 on the whole (the reference): the stage states in full.
template <class System, class Observer>
IntegrationSummary LinearPartRk4::IntegrateRk4(System& system, Eigen::VectorXd& z,
                                               Eigen::VectorXd& p, long steps,
                                               Observer&& observer) const {
  IntegrationSummary s;
  s.min_step = s.max_step = h_;
  const long r = g_.cols(), n = z.size(), m = p.size(), k = rows_.rows();
  Eigen::VectorXd w(r), zs(n), tmp(n), acc(n), y(k);
  Eigen::VectorXd d1(m), d2(m), d3(m), d4(m), ps(m);
  const double h = h_;
  for (long i = 0;; ++i) {
    core::CheckDeadline();
    y.noalias() = rows_ * z;
    if (!StartStep(system, i, steps, y, z, p, &w, &d1, observer, &s)) return s;
    Apply(kMatrix, z, &acc);
    acc.noalias() += g_ * w;  // k1
    zs = z + (0.5 * h) * acc;
    const double fractions[3] = {0.5, 0.5, 1.0};
    const long times[3] = {2 * i + 1, 2 * i + 1, 2 * i + 2};
    Eigen::VectorXd* rates[3] = {&d2, &d3, &d4};
    const Eigen::VectorXd* previous[3] = {&d1, &d2, &d3};
    for (int stage = 0; stage < 3; ++stage) {
      ps = p + (fractions[stage] * h) * *previous[stage];
      y.noalias() = rows_ * zs;
      system.Inputs(times[stage], y, ps, false, &w, rates[stage]);
      Apply(kMatrix, zs, &tmp);
      tmp.noalias() += g_ * w;  // k2, k3, k4
      acc += (stage < 2 ? 2.0 : 1.0) * tmp;
      if (stage < 2) zs = z + (fractions[stage + 1] * h) * tmp;
    }
    z += (h / 6.0) * acc;
    p += (h / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    s.rhs_evaluations += 3;
    ++s.accepted_steps;
  }
}

inline void LinearPartRk4::Apply(Operator op, const Eigen::VectorXd& x,
                                 Eigen::VectorXd* out) const {
  if (blocks_.empty()) {
    out->noalias() = dense_[op] * x;
    return;
  }
  for (const Block& b : blocks_) {
    const Eigen::Matrix2d& e = b.op[op];
    if (b.size == 1) {
      (*out)[b.start] = e(0, 0) * x[b.start];
    } else {
      const double x0 = x[b.start], x1 = x[b.start + 1];
      (*out)[b.start] = e(0, 0) * x0 + e(0, 1) * x1;
      (*out)[b.start + 1] = e(1, 0) * x0 + e(1, 1) * x1;
    }
  }
}

}  // namespace railopt::ode
