// ode::LinearPartRk4 forms Lawson's stages in output space (linear_part_rk4.h).
// Here it is checked against the same scheme written with full stage states
// (z2 = E (z + h/2 g1), z3 = E z + h/2 g2, z4 = E^2 z + h E g3,
// z+ = E^2 z + h/6 (E^2 g1 + 2 E (g2 + g3) + g4)), on a block-diagonal and a
// dense A, with inputs that depend nonlinearly on the outputs and on time.
#include <railopt/ode/linear_part_rk4.h>

#include <cmath>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

namespace railopt::ode {
namespace {

// w = (sin(t) - y0^3, cos(2 t) y1) and p' = -p + y0: nonlinear in the outputs.
struct CubicSystem {
  double h;
  void Inputs(long half_step, const Eigen::Ref<const Eigen::VectorXd>& y, const Eigen::VectorXd& p,
              bool, Eigen::VectorXd* w, Eigen::VectorXd* dp) const {
    const double t = 0.5 * h * static_cast<double>(half_step);
    (*w)[0] = std::sin(t) - y[0] * y[0] * y[0];
    (*w)[1] = std::cos(2.0 * t) * y[1];
    (*dp)[0] = -p[0] + y[0];
  }
};

struct Problem {
  Eigen::MatrixXd a, g, s;
};

// The reference: the same scheme on full stage states.
Eigen::VectorXd FullStateLawson(const Problem& q, double h, long steps, double* p_end) {
  const Eigen::MatrixXd e = (q.a * (0.5 * h)).exp(), e2 = e * e;
  CubicSystem system{h};
  Eigen::VectorXd z = Eigen::VectorXd::Zero(q.a.rows()), p = Eigen::VectorXd::Zero(1);
  z[0] = 0.3;
  Eigen::VectorXd w(2), d1(1), d2(1), d3(1), d4(1);
  auto inputs = [&](long half, const Eigen::VectorXd& zs, const Eigen::VectorXd& ps,
                    Eigen::VectorXd* d) {
    const Eigen::VectorXd y = q.s * zs;
    system.Inputs(half, y, ps, false, &w, d);
    return Eigen::VectorXd(q.g * w);
  };
  for (long i = 0; i < steps; ++i) {
    const Eigen::VectorXd g1 = inputs(2 * i, z, p, &d1);
    const Eigen::VectorXd g2 = inputs(2 * i + 1, e * (z + 0.5 * h * g1), p + 0.5 * h * d1, &d2);
    const Eigen::VectorXd g3 = inputs(2 * i + 1, e * z + 0.5 * h * g2, p + 0.5 * h * d2, &d3);
    const Eigen::VectorXd g4 = inputs(2 * i + 2, e2 * z + h * e * g3, p + h * d3, &d4);
    z = e2 * z + h / 6.0 * (e2 * g1 + 2.0 * e * (g2 + g3) + g4);
    p += h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
  }
  *p_end = p[0];
  return z;
}

Problem MakeProblem(bool block_diagonal) {
  Problem q;
  q.a = Eigen::MatrixXd::Zero(5, 5);
  q.a.block(0, 0, 2, 2) << -0.4, 6.0, -6.0, -0.4;  // a lightly damped mode
  q.a.block(2, 2, 2, 2) << -3.0, 1.5, -1.5, -3.0;
  q.a(4, 4) = -800.0;  // stiff: h |lambda| = 8 at h = 0.01
  if (!block_diagonal) q.a(0, 4) = 2.0;
  q.g = Eigen::MatrixXd::Zero(5, 2);
  q.g << 1.0, 0.0, 0.5, 0.2, 0.0, 1.0, -0.3, 0.4, 50.0, 0.0;
  q.s = Eigen::MatrixXd::Zero(2, 5);
  q.s << 1.0, 0.0, 0.5, 0.0, 0.1, 0.0, 1.0, 0.0, -0.2, 0.0;
  return q;
}

TEST(LinearPartRk4, OutputSpaceStagesEqualTheFullStateScheme) {
  for (const bool block_diagonal : {true, false}) {
    const Problem q = MakeProblem(block_diagonal);
    const double h = 0.01;
    const long steps = 2000;
    const LinearPartRk4 stepper(q.a, q.g, q.s, h, LinearPartMethod::kLawsonRk4);
    EXPECT_EQ(stepper.block_diagonal(), block_diagonal);
    CubicSystem system{h};
    Eigen::VectorXd z = Eigen::VectorXd::Zero(5), p = Eigen::VectorXd::Zero(1);
    z[0] = 0.3;
    const IntegrationSummary s =
        stepper.Integrate(system, z, p, steps, [](long, const auto&, const auto&) { return true; });
    ASSERT_EQ(s.accepted_steps, steps);
    double p_reference = 0.0;
    const Eigen::VectorXd reference = FullStateLawson(q, h, steps, &p_reference);
    // The two differ only in the order of the operations: rounding, 1e-16
    // per operation, grown over 2000 steps of a damped system to well under 1e-12.
    EXPECT_LT((z - reference).norm(), 1e-12 * reference.norm()) << block_diagonal;
    EXPECT_NEAR(p[0], p_reference, 1e-12 * std::abs(p_reference)) << block_diagonal;
    EXPECT_GT(reference.norm(), 1e-3);  // the inputs kept the state moving
  }
}

}  // namespace
}  // namespace railopt::ode
