#include <railopt/ode/rk4.h>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace railopt::ode {
namespace {

// y' = -2 y + sin(3 t), y(0) = 1: exact solution known.
double Exact(double t) {
  const double a = 2.0, w = 3.0;
  const double c = (a * std::sin(w * t) - w * std::cos(w * t)) / (a * a + w * w);
  const double c0 = -w / (a * a + w * w);
  return (1.0 - c0) * std::exp(-a * t) + c;
}

double ErrorAt(double dt) {
  State<1> y = {1.0};
  auto rhs = [](double t, const State<1>& x, State<1>& d) {
    d[0] = -2.0 * x[0] + std::sin(3.0 * t);
  };
  const long steps = std::lround(1.0 / dt);
  const IntegrationSummary s =
      IntegrateRk4<1>(rhs, y, 0.0, dt, steps, [](long, double, const State<1>&) { return true; });
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.accepted_steps, steps);
  EXPECT_EQ(s.rhs_evaluations, 4 * steps);
  return std::abs(y[0] - Exact(1.0));
}

TEST(Rk4Test, FourthOrderConvergence) {
  const double e1 = ErrorAt(0.01), e2 = ErrorAt(0.005);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 4.0, 0.15);
}

// A sampled system whose input u is held over the step: y' = u(t_n). RK4 with a
// constant derivative is exact Euler on the held input, so y_n = sum u(t_i) dt.
struct HeldInput {
  double held = 0.0;
  int samples = 0;
  void Sample(double t, const State<1>&) {
    held = std::cos(t);
    ++samples;
  }
  void Derivative(double, const State<1>&, State<1>& d) const { d[0] = held; }
};

TEST(Rk4Test, SampledStructureHoldsTheOncePerStepBlock) {
  HeldInput system;
  State<1> y = {0.0};
  const double dt = 0.1;
  const IntegrationSummary s = IntegrateSampledRk4<1>(
      system, y, 0.0, dt, 10, [](long, double, const State<1>&) { return true; });
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(system.samples, 11);  // steps + the final sample at t_end, as DYSYS
  double sum = 0.0;
  for (int i = 0; i < 10; ++i) sum += std::cos(i * dt) * dt;
  EXPECT_NEAR(y[0], sum, 1e-14);
  EXPECT_GT(std::abs(y[0] - std::sin(1.0)), 1e-3);  // differs from the continuous answer
}

TEST(Rk4Test, NonFiniteStateIsAStatus) {
  State<1> y = {1.0};
  auto rhs = [](double, const State<1>& x, State<1>& d) {
    d[0] = x[0] > 2.0 ? std::numeric_limits<double>::quiet_NaN() : 10.0;
  };
  const IntegrationSummary s =
      IntegrateRk4<1>(rhs, y, 0.0, 0.1, 100, [](long, double, const State<1>&) { return true; });
  EXPECT_EQ(s.termination, Termination::kNonFinite);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.BriefReport().find("non-finite"), std::string::npos);
}

TEST(Rk4Test, ObserverCanStop) {
  State<1> y = {0.0};
  auto rhs = [](double, const State<1>&, State<1>& d) { d[0] = 1.0; };
  const IntegrationSummary s =
      IntegrateRk4<1>(rhs, y, 0.0, 0.1, 100, [](long i, double, const State<1>&) { return i < 5; });
  EXPECT_EQ(s.termination, Termination::kStoppedByObserver);
  EXPECT_NEAR(y[0], 0.5, 1e-12);
}

}  // namespace
}  // namespace railopt::ode
