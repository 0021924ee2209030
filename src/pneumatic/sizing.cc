#include <railopt/pneumatic/sizing.h>

#include <cmath>

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::pneumatic {

double PistonArea(double peak_force, double fraction, double pressure_difference) {
  RAILOPT_CHECK(fraction > 0.0 && pressure_difference > 0.0, "positive pressure drop");
  return peak_force / (fraction * pressure_difference);  // eq 4.5.1
}

double NominalChamberPressure(const OrificeFlow& flow, double ps, double pe) {
  RAILOPT_CHECK(ps > pe && pe > 0.0, "supply above exhaust");
  // Residual of eq 4.5.3: exhaust leak minus supply leak; decreasing... solve by
  // bisection on (pe, ps), where the residual changes sign.
  auto residual = [&](double pv) { return pv * flow.F1(pe / pv) - ps * flow.F1(pv / ps); };
  double lo = pe * (1.0 + 1.0e-12), hi = ps * (1.0 - 1.0e-12);
  double f_lo = residual(lo);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f_mid = residual(mid);
    if ((f_mid < 0.0) == (f_lo < 0.0)) {
      lo = mid;
      f_lo = f_mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double DisplacedVolume(double strokes, double chambers, double area, double peak_stroke) {
  return strokes * chambers * area * 2.0 * peak_stroke;  // eq 4.5.5
}

double AccumulatorVolume(double mean_pressure, double pressure_drop, double displaced_volume) {
  RAILOPT_CHECK(pressure_drop > 0.0, "positive accumulator pressure drop");
  return mean_pressure / pressure_drop * displaced_volume;  // eq 4.4.13
}

double SpecificWorkIsothermal(double R, double temperature, double p_in, double p_out) {
  return R * temperature * std::log(p_out / p_in);  // eq 4.4.16
}

double SpecificWorkAdiabatic(double k, double R, double temperature, double p_in, double p_out) {
  return k / (k - 1.0) * R * temperature * (std::pow(p_out / p_in, (k - 1.0) / k) - 1.0);  // 4.4.17
}

double SpecificWorkHpSecPerLbm(double specific_work) {
  // in^2/s^2 times the mass of one lbm (lbf-s^2/in) is in-lbf per lbm.
  return specific_work * units::ToInternal(1.0, "lbm") / units::kInLbfPerSecPerHp;
}

double CompressorPowerHp(double flow_lbm_s, double specific_work) {
  return flow_lbm_s * SpecificWorkHpSecPerLbm(specific_work);  // eq 4.4.18
}

double FreeAirFlowCfm(double flow_lbm_s, double R, double temperature, double pressure) {
  const double mass_flow = flow_lbm_s * units::ToInternal(1.0, "lbm");  // lbf-s^2/in per s
  const double in3_per_s = mass_flow * R * temperature / pressure;
  return in3_per_s * 60.0 / 1728.0;
}

double PowerCoefficientIsothermal(double p_n, double p_in, double p_supply) {
  return p_n * std::log(p_supply / p_in);  // eq 5.5.5-5.5.6
}

double PowerCoefficientAdiabatic(double k, double p_n, double p_in, double p_supply) {
  return p_n * k / (k - 1.0) * (std::pow(p_supply / p_in, (k - 1.0) / k) - 1.0);
}

double ValveResistance(double time_constant, double volume, double bulk_modulus) {
  return time_constant / (volume / bulk_modulus);  // eqs 3.5.1-3.5.2
}

CompressorPower CompressorPowerOf(double flow_lbm_s, double actuators, const GasProperties& gas,
                                  const SupplyConditions& supply) {
  const double pe = supply.exhaust_pressure, ps = supply.supply_pressure;
  const double temp = supply.temperature;
  CompressorPower power;
  power.isothermal_hp =
      actuators * CompressorPowerHp(flow_lbm_s, SpecificWorkIsothermal(gas.R, temp, pe, ps));
  power.adiabatic_hp =
      actuators * CompressorPowerHp(flow_lbm_s, SpecificWorkAdiabatic(gas.k, gas.R, temp, pe, ps));
  return power;
}

}  // namespace railopt::pneumatic
