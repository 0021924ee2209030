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
// The system provides
//   void Inputs(long half_step, const Eigen::VectorXd& z, const Eigen::VectorXd& p,
//               bool step_start, Eigen::VectorXd* w, Eigen::VectorXd* dp);
// at time half_step * h / 2 (2 i at step i's start, 2 i + 1 at its middle), and
// the observer bool observer(long i, const Eigen::VectorXd& z, const Eigen::VectorXd& p)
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
  // a: n x n, g: n x r, step h > 0 (s).
  LinearPartRk4(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, double h,
                LinearPartMethod method);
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

  struct Block {
    int start = 0, size = 1;
    Eigen::Matrix2d op[3];  // E, E^2, A restricted to the block
  };
  Eigen::MatrixXd g_;
  Eigen::MatrixXd dense_[3];  // when A is not block diagonal
  std::vector<Block> blocks_;
  double h_;
  LinearPartMethod method_;
};

template <class System, class Observer>
IntegrationSummary LinearPartRk4::Integrate(System& system, Eigen::VectorXd& z, Eigen::VectorXd& p,
                                            long steps, Observer&& observer) const {
  IntegrationSummary s;
  s.min_step = s.max_step = h_;
  const long r = g_.cols(), n = z.size(), m = p.size();
  Eigen::VectorXd w(r), g1(n), g2(n), g3(n), g4(n), ez(n), e2z(n), zs(n), tmp(n), acc(n);
  Eigen::VectorXd d1(m), d2(m), d3(m), d4(m), ps(m);
  const bool lawson = method_ == LinearPartMethod::kLawsonRk4;
  const double h = h_;
  for (long i = 0;; ++i) {
    core::CheckDeadline();
    system.Inputs(2 * i, z, p, true, &w, &d1);
    ++s.rhs_evaluations;
    ++s.samples;
    s.t_final = static_cast<double>(i) * h;
    if (!z.allFinite() || !p.allFinite() || !w.allFinite()) {
      s.termination = Termination::kNonFinite;
      s.message = "non-finite state at t = " + std::to_string(s.t_final) + " s";
      return s;
    }
    if (!observer(i, z, p)) {
      s.termination = Termination::kStoppedByObserver;
      return s;
    }
    if (i == steps) return s;
    g1.noalias() = g_ * w;
    if (lawson) {
      Apply(kHalfStep, z, &ez);
      tmp = z + (0.5 * h) * g1;
      Apply(kHalfStep, tmp, &zs);
    } else {
      Apply(kMatrix, z, &acc);
      acc += g1;  // k1
      zs = z + (0.5 * h) * acc;
    }
    ps = p + (0.5 * h) * d1;
    system.Inputs(2 * i + 1, zs, ps, false, &w, &d2);
    g2.noalias() = g_ * w;
    if (lawson) {
      zs = ez + (0.5 * h) * g2;
    } else {
      Apply(kMatrix, zs, &tmp);
      tmp += g2;  // k2
      acc += 2.0 * tmp;
      zs = z + (0.5 * h) * tmp;
    }
    ps = p + (0.5 * h) * d2;
    system.Inputs(2 * i + 1, zs, ps, false, &w, &d3);
    g3.noalias() = g_ * w;
    if (lawson) {
      Apply(kFullStep, z, &e2z);
      Apply(kHalfStep, g3, &tmp);
      zs = e2z + h * tmp;
    } else {
      Apply(kMatrix, zs, &tmp);
      tmp += g3;  // k3
      acc += 2.0 * tmp;
      zs = z + h * tmp;
    }
    ps = p + h * d3;
    system.Inputs(2 * i + 2, zs, ps, false, &w, &d4);
    g4.noalias() = g_ * w;
    if (lawson) {
      Apply(kFullStep, g1, &tmp);
      z = e2z + (h / 6.0) * (tmp + g4);
      g2 += g3;
      Apply(kHalfStep, g2, &tmp);
      z += (h / 3.0) * tmp;
    } else {
      Apply(kMatrix, zs, &tmp);
      tmp += g4;  // k4
      acc += tmp;
      z += (h / 6.0) * acc;
    }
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
