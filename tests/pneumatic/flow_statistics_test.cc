// The valve's flows averaged over Gaussian chamber signals (flow_statistics.h):
// the small-signal limit, a brute-force two-dimensional reference, and the
// trends a large pressure excursion must show.
#include <railopt/pneumatic/flow_statistics.h>

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include <railopt/pneumatic/linear_actuator.h>

namespace railopt::pneumatic {
namespace {

// Table 4.5.1's supply and gas with a spool valve (its area does not matter:
// the statistics are per unit area).
struct Valve {
  SupplyConditions supply;
  GasProperties gas;
  ValveOptions options;
  ServoValve servo{options, supply, gas, Failure::kNone};
};

// The same statistics by brute force: A and z on a fine grid, the flows of the
// valve itself, no conditional moments; the mean pressure by bisection.
ChamberFlowStatistics Reference(const Valve& v, double sigma, double rho) {
  constexpr int kGrid = 600;
  constexpr double kRange = 7.0;
  const double h = 2.0 * kRange / kGrid, lo = v.supply.exhaust_pressure * (1 + 1e-12),
               hi = v.supply.supply_pressure * (1 - 1e-12);
  auto density = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  // Every flow is proportional to A: the unit-area flows of each sign, held pressures.
  auto flows = [&](double a, double pa, double pb) {
    const double probe = 0.5 * v.options.max_area;
    const ValveFlows f =
        v.servo.Flows(a > 0 ? probe : -probe, std::clamp(pa, lo, hi), std::clamp(pb, lo, hi));
    const double scale = std::abs(a) / probe;
    return ValveFlows{a, f.w_a * scale, f.w_b * scale, f.supply * scale};
  };
  // (A, z) jointly normal: A = rho z + sqrt(1 - rho^2) e.
  auto expect = [&](double pm, auto&& of) {
    double sum = 0.0;
    for (int i = 0; i <= kGrid; ++i) {
      const double z = -kRange + h * i;
      for (int j = 0; j <= kGrid; ++j) {
        const double e = -kRange + h * j;
        const double a = rho * z + std::sqrt(1.0 - rho * rho) * e, p = sigma * z;
        sum += density(z) * density(e) * h * h * of(a, p, flows(a, pm + 0.5 * p, pm - 0.5 * p));
      }
    }
    return sum;
  };
  double pl = lo, ph = hi;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (pl + ph);
    const double inflow =
        expect(mid, [](double, double, const ValveFlows& f) { return f.w_a + f.w_b; });
    (inflow > 0 ? pl : ph) = mid;
  }
  ChamberFlowStatistics st;
  st.mean_pressure = 0.5 * (pl + ph);
  const double pm = st.mean_pressure;
  const double a_g =
      expect(pm, [](double a, double, const ValveFlows& f) { return a * 0.5 * (f.w_a - f.w_b); });
  const double p_g =
      expect(pm, [](double, double p, const ValveFlows& f) { return p * 0.5 * (f.w_a - f.w_b); });
  const double q = expect(pm, [](double, double, const ValveFlows& f) { return f.supply; });
  const double det = sigma * sigma * (1 - rho * rho);
  st.flow_gain = (sigma * sigma * a_g - rho * sigma * p_g) / det;
  st.leak_per_rms_area = (p_g - rho * sigma * a_g) / det;
  st.supply_gain = q / std::sqrt(2 / std::numbers::pi);
  return st;
}

TEST(FlowStatisticsTest, SmallSignalsGiveTheOperatingPoint) {
  const Valve v;
  const ActuatorOperatingPoint op = FindOperatingPoint(v.servo, v.supply);
  // 0.01 psi of p_d, uncorrelated with A: the pressures stay within 0.005 psi
  // of P_0, where the gains are the small-signal ones to second order.
  const ChamberFlowStatistics st = GaussianChamberFlows(v.servo, v.supply, {0.01, 0.0}, 100.0);
  EXPECT_NEAR(st.mean_pressure, op.pressure, 1e-7 * op.pressure);
  EXPECT_NEAR(st.flow_gain, op.flow_gain(), 1e-7 * op.flow_gain());
  EXPECT_NEAR(st.supply_gain, op.fill_gain, 1e-7 * op.fill_gain);
  // The leak is dG/dp_d at P_0 times E|A|: -sqrt(2/pi) (dphi_v/dP - dphi_f/dP) / 4,
  // the derivatives by central differences of the valve's own flows.
  const double probe = 0.5 * v.options.max_area, h = 1e-3;
  auto fill = [&](double p) { return v.servo.Flows(probe, p, p).w_a / probe; };
  auto vent = [&](double p) { return -v.servo.Flows(-probe, p, p).w_a / probe; };
  const double dfill = (fill(op.pressure + h) - fill(op.pressure - h)) / (2 * h);
  const double dvent = (vent(op.pressure + h) - vent(op.pressure - h)) / (2 * h);
  const double leak = -std::sqrt(2 / std::numbers::pi) * (dvent - dfill) / 4;
  // (The differences of 1e-3 psi and the 0.01 psi excursion: errors of order 1e-6.)
  EXPECT_NEAR(st.leak_per_rms_area, leak, 1e-5 * std::abs(leak));
  // A correlation moves the mean pressure to first order in the excursion
  // (the valve fills the chamber that is already the higher one).
  const ChamberFlowStatistics c = GaussianChamberFlows(v.servo, v.supply, {0.01, 0.3}, 100.0);
  EXPECT_LT(c.mean_pressure, op.pressure);
  EXPECT_NEAR(c.mean_pressure, op.pressure, 1e-5 * op.pressure);
}

TEST(FlowStatisticsTest, AgreesWithABruteForceReference) {
  const Valve v;
  // The thesis design's signals in the time domain (sigma 55 psi, rho 0.35), a
  // small one and a large one with the other sign of correlation.
  for (const auto& [sigma, rho] : {std::pair{55.0, 0.35}, {20.0, 0.1}, {80.0, -0.5}}) {
    const ChamberFlowStatistics st = GaussianChamberFlows(v.servo, v.supply, {sigma, rho}, 116.8);
    const ChamberFlowStatistics ref = Reference(v, sigma, rho);
    // The reference's own error: a 600 x 600 grid over +-7 sigma that does not
    // resolve the kink at A = 0, about 0.1 % (0.2 % for the leak: the
    // difference of two moments).
    EXPECT_NEAR(st.mean_pressure, ref.mean_pressure, 2e-3 * ref.mean_pressure) << sigma;
    EXPECT_NEAR(st.flow_gain, ref.flow_gain, 2e-3 * ref.flow_gain) << sigma;
    EXPECT_NEAR(st.leak_per_rms_area, ref.leak_per_rms_area, 5e-3 * std::abs(ref.leak_per_rms_area))
        << sigma;
    EXPECT_NEAR(st.supply_gain, ref.supply_gain, 2e-3 * ref.supply_gain) << sigma;
  }
}

TEST(FlowStatisticsTest, LargeExcursionsLowerThePressureAndTheGain) {
  // Near the supply the filling flow collapses: the mean pressure falls below
  // the small-signal point and the flow gain falls. (The leak first grows with
  // the excursion, then falls once a chamber sits at a bound much of the time,
  // where its flow no longer changes with p_d.)
  const Valve v;
  double last_pressure = 1e9, last_gain = 1e9;
  for (double sigma : {5.0, 20.0, 40.0, 60.0, 90.0}) {
    const ChamberFlowStatistics st = GaussianChamberFlows(v.servo, v.supply, {sigma, 0.3}, 116.8);
    EXPECT_LT(st.mean_pressure, last_pressure) << sigma;
    EXPECT_LT(st.flow_gain, last_gain) << sigma;
    EXPECT_LT(st.leak_per_rms_area, 0.0) << sigma;
    last_pressure = st.mean_pressure;
    last_gain = st.flow_gain;
  }
}

TEST(FlowStatisticsTest, TheGuessDoesNotChangeTheAnswer) {
  const Valve v;
  const ChamberFlowStatistics a = GaussianChamberFlows(v.servo, v.supply, {55.0, 0.35}, 20.0);
  const ChamberFlowStatistics b = GaussianChamberFlows(v.servo, v.supply, {55.0, 0.35}, 140.0);
  EXPECT_NEAR(a.mean_pressure, b.mean_pressure, 1e-6 * a.mean_pressure);
  EXPECT_NEAR(a.flow_gain, b.flow_gain, 1e-6 * a.flow_gain);
}

}  // namespace
}  // namespace railopt::pneumatic
