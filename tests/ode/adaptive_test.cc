#include <railopt/ode/adaptive.h>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace railopt::ode {
namespace {

// Harmonic oscillator x'' = -w^2 x: x = cos(w t).
TEST(AdaptiveTest, MatchesKnownSolutionAtEverySample) {
  const double w = 2.0 * 3.14159265358979;
  State<2> y = {1.0, 0.0};
  auto rhs = [w](double, const State<2>& x, State<2>& d) {
    d[0] = x[1];
    d[1] = -w * w * x[0];
  };
  AdaptiveOptions options;
  options.rtol = 1e-9;
  options.atol = 1e-11;
  double worst = 0.0;
  long calls = 0;
  const IntegrationSummary s = IntegrateAdaptive<2>(
      rhs, y, 0.0, 0.001, 3000, options, false, [&](long i, double t, const State<2>& x) {
        EXPECT_NEAR(t, 0.001 * static_cast<double>(i), 1e-12);
        worst = std::max(worst, std::abs(x[0] - std::cos(w * t)));
        ++calls;
        return true;
      });
  EXPECT_TRUE(s.ok()) << s.BriefReport();
  EXPECT_EQ(calls, 3001);
  EXPECT_LT(worst, 1e-7);             // dense output is 4th order; tolerance 1e-9 on the steps
  EXPECT_LT(s.accepted_steps, 3000);  // free steps are longer than the sample interval
  EXPECT_GT(s.rhs_evaluations, 5 * s.accepted_steps);
  EXPECT_NEAR(s.t_final, 3.0, 1e-12);
}

TEST(AdaptiveTest, StopAtSamplesLetsTheObserverSwitchDiscreteState) {
  // y' = u with u toggled by the observer at each sample: a sampled controller.
  double u = 1.0;
  State<1> y = {0.0};
  auto rhs = [&u](double, const State<1>&, State<1>& d) { d[0] = u; };
  const IntegrationSummary s = IntegrateAdaptive<1>(rhs, y, 0.0, 0.1, 10, AdaptiveOptions(), true,
                                                    [&u](long i, double, State<1>&) {
                                                      u = (i % 2 == 0) ? 1.0 : -1.0;
                                                      return true;
                                                    });
  EXPECT_TRUE(s.ok());
  EXPECT_NEAR(y[0], 0.0, 1e-12);  // +0.1 -0.1 +0.1 ... over 10 intervals
}

TEST(AdaptiveTest, FailuresAreStatuses) {
  State<1> y = {1.0};
  // Finite-time blow-up y' = y^2 at t = 1: the controller cannot pass it.
  auto blowup = [](double, const State<1>& x, State<1>& d) { d[0] = x[0] * x[0]; };
  AdaptiveOptions options;
  options.max_steps = 100000;
  IntegrationSummary s = IntegrateAdaptive<1>(blowup, y, 0.0, 0.5, 4, options, false,
                                              [](long, double, const State<1>&) { return true; });
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.termination, Termination::kSuccess);
  EXPECT_LT(s.t_final, 1.0 + 1e-6);

  y = {1.0};
  options.max_steps = 3;
  auto fast = [](double t, const State<1>&, State<1>& d) { d[0] = std::cos(100.0 * t); };
  s = IntegrateAdaptive<1>(fast, y, 0.0, 1.0, 1, options, false,
                           [](long, double, const State<1>&) { return true; });
  EXPECT_EQ(s.termination, Termination::kMaxSteps);

  y = {1.0};
  auto nan = [](double t, const State<1>&, State<1>& d) {
    d[0] = t > 0.3 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  };
  s = IntegrateAdaptive<1>(nan, y, 0.0, 0.1, 10, AdaptiveOptions(), false,
                           [](long, double, const State<1>&) { return true; });
  EXPECT_EQ(s.termination, Termination::kNonFinite);
}

TEST(AdaptiveTest, OptionsValidation) {
  AdaptiveOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.rtol = 0.0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_FALSE(error.empty());
  o = AdaptiveOptions();
  o.max_steps = 0;
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace railopt::ode
