#include <railopt/pneumatic/flow_statistics.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <railopt/core/error.h>

namespace railopt::pneumatic {
namespace {

// The expectations over p_d = sigma z, z standard normal, are Gauss-Legendre
// sums on panels of z in [-8, 8], split at 0, +-1.5, +-3, +-5 and wherever a
// chamber pressure reaches the supply or the exhaust (the flows' kinks): 0.01 %
// of a brute-force reference at the thesis design's signals
// (tests/pneumatic/flow_statistics_test.cc). Over A, given z, they are exact.
constexpr double kRange = 8.0;
constexpr int kNodesPerPanel = 4;
constexpr int kMaxPanels = 12;  // the ten fixed cuts and four kinks
constexpr std::array<double, 9> kFixedCuts = {-8.0, -5.0, -3.0, -1.5, 0.0, 1.5, 3.0, 5.0, 8.0};
constexpr std::array<double, kNodesPerPanel> kLegendreX = {-0.8611363115940526, -0.3399810435848563,
                                                           0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, kNodesPerPanel> kLegendreW = {0.3478548451374538, 0.6521451548625461,
                                                           0.6521451548625461, 0.3478548451374538};

double NormalDensity(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
}
double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

// The nodes z and weights (the normal density included, summing to 1).
struct Quadrature {
  std::array<double, kNodesPerPanel * kMaxPanels> z{}, w{};
  int size = 0;
};

Quadrature Nodes(double mean_pressure, double sigma, const SupplyConditions& s) {
  std::array<double, kMaxPanels + 1> cuts{};
  int n = 0;
  for (double cut : kFixedCuts) cuts[n++] = cut;
  // P_a = P_m + sigma z / 2 and P_b = P_m - sigma z / 2 reach a bound.
  const double to_supply = 2.0 * (s.supply_pressure - mean_pressure) / sigma;
  const double to_exhaust = 2.0 * (mean_pressure - s.exhaust_pressure) / sigma;
  for (double kink : {to_supply, -to_supply, to_exhaust, -to_exhaust})
    if (std::abs(kink) < kRange) cuts[n++] = kink;
  std::sort(cuts.begin(), cuts.begin() + n);
  Quadrature q;
  double total = 0.0;
  for (int p = 0; p + 1 < n; ++p) {
    const double lo = cuts[p], hi = cuts[p + 1], half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    if (!(half > 0.0)) continue;
    for (int i = 0; i < kNodesPerPanel; ++i) {
      const double z = mid + half * kLegendreX[i];
      q.z[q.size] = z;
      q.w[q.size] = half * kLegendreW[i] * NormalDensity(z);
      total += q.w[q.size++];
    }
  }
  for (int i = 0; i < q.size; ++i) q.w[i] /= total;
  return q;
}

// The flows per unit area at (p_a, p_b), each held within [P_e, P_s], for the
// area positive (a fills, b vents) and negative (per unit of |A|).
struct UnitFlows {
  double plus_a, plus_b, plus_supply, minus_a, minus_b, minus_supply;
};

UnitFlows FlowsPerArea(const ServoValve& valve, const SupplyConditions& s, double pa, double pb) {
  const double lo = s.exhaust_pressure * (1.0 + 1e-12), hi = s.supply_pressure * (1.0 - 1e-12);
  pa = std::clamp(pa, lo, hi);
  pb = std::clamp(pb, lo, hi);
  // Flows are proportional to the area: half the saturation area gives them.
  const double probe = 0.5 * valve.options().max_area;
  const ValveFlows plus = valve.Flows(probe, pa, pb), minus = valve.Flows(-probe, pa, pb);
  return {plus.w_a / probe,  plus.w_b / probe,  plus.supply / probe,
          minus.w_a / probe, minus.w_b / probe, minus.supply / probe};
}

// E[A+ | z], E[A- | z], E[A A+ | z] and E[A A- | z] for A of unit rms with
// correlation rho to z: A | z is normal with mean rho z and rms sqrt(1 - rho^2).
struct AreaMoments {
  double plus, minus, a_plus, a_minus;
  double filling;  // P(A > 0 | z): the share of time the valve fills chamber a
};

AreaMoments Conditional(double rho, double z) {
  const double m = rho * z, s = std::sqrt(std::max(0.0, 1.0 - rho * rho));
  if (!(s > 1e-12)) {
    const double plus = std::max(m, 0.0), minus = std::max(-m, 0.0);
    return {plus, minus, m * plus, -m * minus, m > 0.0 ? 1.0 : 0.0};
  }
  const double u = m / s, cdf = NormalCdf(u), pdf = NormalDensity(u);
  const double plus = m * cdf + s * pdf, second = m * m + s * s;
  return {plus, plus - m, second * cdf + m * s * pdf, -(second * (1.0 - cdf) - m * s * pdf), cdf};
}

}  // namespace

ChamberFlowStatistics GaussianChamberFlowsAt(const ServoValve& valve,
                                             const SupplyConditions& supply,
                                             const ChamberSignals& signals, double pm) {
  RAILOPT_CHECK(signals.rms_pressure_difference >= 0.0 && std::abs(signals.correlation) <= 1.0,
                "chamber signals: rms >= 0, |correlation| <= 1");
  const double sigma = std::max(signals.rms_pressure_difference, 1e-4);
  const double rho = signals.correlation;
  // The slope of the mean inflow by a difference of kStep psi on the same nodes.
  constexpr double kStep = 0.01;
  // K_q = E[dG/dA] (G = (W_a - W_b) / 2), the supply flow, the mean inflow
  // E[W_a + W_b], and K_p from the regression on (A, p_d) of G - G_0, G_0 =
  // A+ G+(0) + A- G-(0) its part at p_d = 0 (whose moments are exact: E[A G_0]
  // = (G+(0) - G-(0)) / 2 and E[z G_0] = rho E[A G_0]), so that the normal
  // equations do not cancel to O(sigma) at small signals. (The leak as
  // E[dG/dp_d] would integrate the filling flow's 1 / sqrt(P_s - P)
  // derivative near the supply.)
  const UnitFlows f0 = FlowsPerArea(valve, supply, pm, pm);
  const double g0_plus = 0.5 * (f0.plus_a - f0.plus_b), g0_minus = 0.5 * (f0.minus_a - f0.minus_b);
  double flow_gain = 0.0, a_g = 0.0, z_g = 0.0, supply_flow = 0.0, inflow = 0.0, inflow_up = 0.0;
  const Quadrature q = Nodes(pm, sigma, supply);
  for (int i = 0; i < q.size; ++i) {
    const double z = q.z[i], p = sigma * z, w = q.w[i];
    const UnitFlows f = FlowsPerArea(valve, supply, pm + 0.5 * p, pm - 0.5 * p);
    const UnitFlows up = FlowsPerArea(valve, supply, pm + kStep + 0.5 * p, pm + kStep - 0.5 * p);
    const AreaMoments a = Conditional(rho, z);
    const double g_plus = 0.5 * (f.plus_a - f.plus_b), g_minus = 0.5 * (f.minus_a - f.minus_b);
    flow_gain += w * (a.filling * g_plus - (1.0 - a.filling) * g_minus);
    const double dp = g_plus - g0_plus, dm = g_minus - g0_minus;  // G - G_0 per unit A+-
    a_g += w * (a.a_plus * dp + a.a_minus * dm);
    z_g += w * z * (a.plus * dp + a.minus * dm);
    supply_flow += w * (a.plus * f.plus_supply + a.minus * f.minus_supply);
    inflow += w * (a.plus * (f.plus_a + f.plus_b) + a.minus * (f.minus_a + f.minus_b));
    inflow_up += w * (a.plus * (up.plus_a + up.plus_b) + a.minus * (up.minus_a + up.minus_b));
  }
  ChamberFlowStatistics st;
  st.mean_pressure = pm;
  st.flow_gain = flow_gain;
  st.leak_per_rms_area = (z_g - rho * a_g) / (std::max(1.0 - rho * rho, 1e-6) * sigma);
  st.supply_gain = supply_flow / std::sqrt(2.0 / std::numbers::pi);  // E|A| of unit rms
  st.mean_inflow = inflow;
  st.inflow_slope = (inflow_up - inflow) / kStep;
  return st;
}

double NextMeanPressure(const ChamberFlowStatistics& at, const SupplyConditions& supply) {
  // The inflow falls as the mean pressure rises (less filling, more venting):
  // a slope that is not negative (no flow at all) leaves the pressure.
  if (!(at.inflow_slope < 0.0)) return at.mean_pressure;
  const double lo = supply.exhaust_pressure * (1.0 + 1e-9),
               hi = supply.supply_pressure * (1.0 - 1e-9);
  return std::clamp(at.mean_pressure - at.mean_inflow / at.inflow_slope, lo, hi);
}

ChamberFlowStatistics GaussianChamberFlows(const ServoValve& valve, const SupplyConditions& supply,
                                           const ChamberSignals& signals, double pressure_guess) {
  // Newton's method on the mean inflow, kept inside its bracket (a sign change
  // found on the way) by bisection.
  double lo = supply.exhaust_pressure, hi = supply.supply_pressure;
  double p = std::clamp(pressure_guess, lo + 1e-6 * hi, hi - 1e-6 * hi);
  ChamberFlowStatistics st;
  for (int it = 0; it < 100; ++it) {
    st = GaussianChamberFlowsAt(valve, supply, signals, p);
    (st.mean_inflow > 0.0 ? lo : hi) = p;
    double next = NextMeanPressure(st, supply);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - p) <= 1e-9 * supply.supply_pressure || hi - lo <= 1e-9 * hi) break;
    p = next;
  }
  return st;
}

}  // namespace railopt::pneumatic
