// The ride controller's sensor chain (vehicle/sensor_chain.h): its exact
// response, its rational realization and that realization in the car.
#include <railopt/vehicle/sensor_chain.h>

#include <cmath>
#include <complex>

#include <railopt/core/units.h>
#include <railopt/vehicle/active_control.h>
#include <railopt/vehicle/sampled_controller.h>

#include <gtest/gtest.h>

namespace railopt::vehicle {
namespace {

using Cx = std::complex<double>;

Cx AtHz(const SisoStateSpace& ss, double f_hz) { return ss.Laplace(Cx(0.0, units::kTwoPi * f_hz)); }

TEST(SensorChainTest, ButterworthHasItsMaximallyFlatMagnitude) {
  // |B_n(jw)|^2 = 1 / (1 + (w / w_f)^(2n)) for every order (the defining
  // property; the realization is exact, so rounding sets the tolerance).
  for (int order = 1; order <= 6; ++order) {
    const SisoStateSpace b = ButterworthFilter(order, units::kTwoPi * 100.0);
    ASSERT_EQ(b.states(), order);
    for (double f : {1.0, 30.0, 100.0, 250.0, 1000.0}) {
      const double expected = 1.0 / (1.0 + std::pow(f / 100.0, 2 * order));
      EXPECT_NEAR(std::norm(AtHz(b, f)), expected, 1e-10 * (1.0 + expected)) << order << " " << f;
      SensorChain chain;
      chain.filter_hz = 100.0;
      chain.filter_order = order;
      EXPECT_NEAR(std::abs(chain.Response(units::kTwoPi * f) - AtHz(b, f)), 0.0, 1e-10);
    }
  }
}

TEST(SensorChainTest, PadeDelayIsAllPassAndConvergesToTheDelay) {
  for (int order = 1; order <= 5; ++order) {
    const SisoStateSpace d = PadeDelay(order, 1e-3);
    for (double f : {10.0, 100.0, 1000.0}) EXPECT_NEAR(std::abs(AtHz(d, f)), 1.0, 1e-10);
  }
  // The [3/3] approximant's error is x^7 / 100800 to leading order (x = w tau):
  // at w tau = 0.5, 8e-8.
  const double w = 0.5 / 1e-3;
  const Cx exact = std::exp(Cx(0.0, -0.5));
  EXPECT_LT(std::abs(PadeDelay(3, 1e-3).Laplace(Cx(0.0, w)) - exact), 2e-7);
  EXPECT_GT(std::abs(PadeDelay(1, 1e-3).Laplace(Cx(0.0, w)) - exact), 1e-3);
}

TEST(SensorChainTest, TheRationalChainFollowsTheExactOneBelowNyquist) {
  // The joint study's chain: 100 Hz 2-pole filter, 500 Hz sampling, 1 ms.
  // Below the Nyquist frequency the realization stays within 0.6 % of the
  // passband (the documented accuracy of kPadeOrder = 3); above it the
  // continuous hold is no longer the sampled loop anyway (aliasing).
  SensorChain chain;
  chain.filter_hz = 100.0;
  chain.sample_hz = 500.0;
  chain.delay_s = 1e-3;
  const SisoStateSpace ss = RealizeSensorChain(chain);
  EXPECT_EQ(ss.states(), 2 + 2 * kPadeOrder);
  double worst = 0.0;
  for (double f = 0.1; f <= 250.0; f *= 1.05)
    worst = std::max(worst, std::abs(AtHz(ss, f) - chain.Response(units::kTwoPi * f)));
  EXPECT_LT(worst, 0.006);
  EXPECT_GT(worst, 0.0);
  // The hold alone: its exact response at 100 Hz, T = 2 ms: sinc and T/2 delay.
  const double x = units::kPi * 100.0 * 2e-3;
  const Cx hold = std::sin(x) / x * std::exp(Cx(0.0, -x));
  EXPECT_LT(std::abs(AtHz(PadeHold(3, 2e-3), 100.0) - hold), 1e-3);
}

TEST(SensorChainTest, SeriesMultipliesTheResponses) {
  const SisoStateSpace p = ButterworthFilter(3, 400.0), q = PadeDelay(2, 2e-3);
  const SisoStateSpace pq = Series(p, q), qp = Series(q, p);
  for (double f : {3.0, 50.0, 300.0}) {
    EXPECT_NEAR(std::abs(AtHz(pq, f) - AtHz(p, f) * AtHz(q, f)), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(AtHz(qp, f) - AtHz(p, f) * AtHz(q, f)), 0.0, 1e-12);
  }
}

TEST(SensorChainTest, AnActuatorCarriesItsChainInEveryForm) {
  // The lag actuator with a chain: Response (direct solves), Laplace and the
  // state space (modal response) agree and equal the product.
  Actuator lag;
  lag.kind = Actuator::Kind::kLag1;
  lag.bandwidth_hz = 5.0;
  SensorChain chain;
  chain.filter_hz = 100.0;
  chain.delay_s = 1e-3;
  lag.command_filter = RealizeSensorChain(chain);
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0.0;
  lag.StateSpace(&a, &b, &c, &d);
  ASSERT_EQ(lag.num_states(), 1 + 2 + kPadeOrder);
  SisoStateSpace ss{a, b, c, d};
  for (double f : {0.5, 5.0, 80.0}) {
    const double w = units::kTwoPi * f;
    const Cx product = AtHz(lag.command_filter, f) / Cx(1.0, w / (units::kTwoPi * 5.0));
    EXPECT_NEAR(std::abs(lag.Response(w) - product), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(lag.Laplace(Cx(0.0, w)) - product), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(AtHz(ss, f) - product), 0.0, 1e-10);
  }
}

}  // namespace
}  // namespace railopt::vehicle

namespace railopt::vehicle {
namespace {

TEST(SampledControllerTest, HoldsEachSampleFromItsDelayToTheNextSample) {
  // 500 Hz, 1 ms, on a 0.125 ms step: the command over a step starting at t
  // is the input sampled at the last multiple of 2 ms not after t - 1 ms.
  SensorChain chain;
  chain.sample_hz = 500.0;
  chain.delay_s = 1e-3;
  const double h = 0.125e-3;
  SampledController c(chain, h);
  ASSERT_EQ(c.num_states(), 0);
  for (long i = 0; i < 200; ++i) {
    const double t = static_cast<double>(i) * h;
    const double applied = c.Step(0, t, /*filtered=*/t);  // a ramp
    const double taken = t < 1e-3 ? 0.0 : std::floor((t - 1e-3) / 2e-3 + 1e-9) * 2e-3;
    EXPECT_NEAR(applied, taken, 1e-12) << "t = " << t;
  }
}

TEST(SampledControllerTest, ItsFilterIsTheButterworthFilter) {
  // The filter's states integrated in time (here by Euler at a fine step) give
  // its step response: a 2-pole Butterworth overshoots by 4.3 %.
  SensorChain chain;
  chain.filter_hz = 100.0;
  SampledController c(chain, 1e-6);
  ASSERT_EQ(c.num_states(), 2);
  double x[2] = {0.0, 0.0}, rates[2], peak = 0.0;
  for (int i = 0; i < 20000; ++i) {  // 20 ms
    c.Rates(x, 1.0, rates);
    for (int j = 0; j < 2; ++j) x[j] += 1e-6 * rates[j];
    peak = std::max(peak, c.Filtered(x, 1.0));
  }
  EXPECT_NEAR(peak, 1.0 + std::exp(-units::kPi), 1e-3);
  EXPECT_NEAR(c.Filtered(x, 1.0), 1.0, 1e-3);
}

}  // namespace
}  // namespace railopt::vehicle
