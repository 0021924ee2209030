// Sizing and thermodynamics of the pneumatic system (sections 3.5, 4.4c-d, 4.5a,
// 5.5). Internal units: in, lbf, s, degR, psia; mass lbf-s^2/in; energy in-lbf.
#pragma once

#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/valve.h>

namespace railopt::pneumatic {

// Eq 4.5.1: piston area A_p = F_max / (fraction * dP), dP = supply - exhaust (psi),
// fraction of dP left across the piston (0.9), in^2.
double PistonArea(double peak_force, double fraction, double pressure_difference);

// Eqs 4.5.2-4.5.4: nominal chamber pressure ratio P_v/P_s of a centred valve with
// equal small leaks to supply and exhaust: solves P_v f1(P_e/P_v) = P_s f1(P_v/P_s)
// for P_v (psia) by bisection; with a choked exhaust this is P_v/P_s = f1(P_v/P_s)
// (0.81 for air). Returns P_v.
double NominalChamberPressure(const OrificeFlow& flow, double supply_pressure,
                              double exhaust_pressure);

// Eq 4.4.13 with 4.5.5: accumulator volume (in^3) that delivers `strokes` full
// strokes (2 x peak stroke) of `chambers` chambers of area `area` with a drop dp.
double DisplacedVolume(double strokes, double chambers, double area, double peak_stroke);
double AccumulatorVolume(double mean_pressure, double pressure_drop, double displaced_volume);

// Eqs 4.4.16-4.4.17 (5.5.1-5.5.2): compressor specific work per unit mass
// (in-lbf per lbf-s^2/in = in^2/s^2) from p_in to p_out at inlet temperature T.
double SpecificWorkIsothermal(double R, double temperature, double p_in, double p_out);
double SpecificWorkAdiabatic(double k, double R, double temperature, double p_in, double p_out);

// Specific work in the thesis' unit hp-s/lbm.
double SpecificWorkHpSecPerLbm(double specific_work);

// Eq 4.4.18: power (hp) of a mass flow given in lbm/s.
double CompressorPowerHp(double flow_lbm_s, double specific_work);

// Eqs 4.4.16-4.4.18: the compressor power (hp) for `actuators` actuators that
// each draw flow_lbm_s, compressing from ambient (P_e, T_s) to P_s. The
// adiabatic figure is the thesis' upper bound, which sizes a compressor (5.5).
struct CompressorPower {
  double isothermal_hp = 0.0;
  double adiabatic_hp = 0.0;
};
CompressorPower CompressorPowerOf(double flow_lbm_s, double actuators, const GasProperties& gas,
                                  const SupplyConditions& supply);

// Free-air volume flow (ft^3/min) of a mass flow (lbm/s) at pressure p (psia) and
// temperature T (degR): Q = m R T / p.
double FreeAirFlowCfm(double flow_lbm_s, double R, double temperature, double pressure);

// Eq 5.5.6: pneumatic power per unit of volume flow Q_n at (P_n, T_n = T_i), psi:
// P_n ln(Ps/Pi) (isothermal) and P_n k/(k-1) ((Ps/Pi)^((k-1)/k) - 1) (adiabatic).
double PowerCoefficientIsothermal(double p_n, double p_in, double p_supply);
double PowerCoefficientAdiabatic(double k, double p_n, double p_in, double p_supply);

// Eqs 3.5.1-3.5.2: tau = R_v C, C = V / beta: largest valve resistance
// (psi per in^3/s) for a time constant tau (s), volume V (in^3), bulk modulus beta (psi).
double ValveResistance(double time_constant, double volume, double bulk_modulus);

}  // namespace railopt::pneumatic
