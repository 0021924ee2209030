#include <railopt/vehicle/pneumatic_car.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <functional>

#include <railopt/core/units.h>
#include <railopt/pneumatic/sizing.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/modal_response.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

bool PneumaticLinearization::IsValid(std::string* error) const {
  if (!(tolerance > 0.0 && tolerance <= 0.1) || max_iterations < 1) {
    if (error) *error = "equivalent linearization needs 0 < tolerance <= 0.1, >= 1 iteration";
    return false;
  }
  return true;
}

Actuator VehicleActuatorOf(const pneumatic::LinearActuator& actuator, double valve_gain) {
  const pneumatic::ActuatorStateSpace ss = actuator.Realize(valve_gain);
  // Vehicle convention: f0 = -F, f_i = -F_des, xi_vehicle = -xi. The command
  // paths keep their sign, the stroke paths change it.
  Actuator act;
  act.kind = Actuator::Kind::kPneumatic;
  StrokeCoupledRealization& r = act.pneumatic;
  r.a = ss.a;
  r.b = ss.b_cmd;
  r.b_y = -ss.b_y;
  r.b_v = -ss.b_v;
  r.b_area = ss.b_area;  // cmd changes sign with the states
  r.c = ss.c;
  r.d = 0.0;
  r.d_y = -ss.d_y;
  r.c_cmd = ss.c_cmd;
  r.d_cmd = ss.d_cmd;
  r.d_cmd_y = -ss.d_cmd_y;
  r.c_area = ss.c_area;
  r.d_area = ss.d_area;
  r.d_area_y = -ss.d_area_y;
  return act;
}

namespace {

// The fixed point N = Phi(N), Phi(N) = erf(A_max / (sqrt 2 sigma(N))). Phi
// rises with N (more loop gain, smaller force error), so g(N) = N - Phi(N) is
// >= 0 at N = 1 and the root is found by secant steps from N = 1, kept inside
// the bracket once g changes sign (Illinois rule). Returns false when it does
// not converge in options.max_iterations evaluations of Phi.
bool SolveGain(const std::function<double(double)>& phi, const PneumaticLinearization& options,
               double* gain, int* evaluations, std::string* why) {
  double x = 1.0, lo = 0.0, hi = 1.0, g_lo = -1.0, g_hi = 0.0, x_prev = 0.0, g_prev = 0.0;
  bool have_lo = false;
  for (int it = 0; it < options.max_iterations; ++it) {
    const double implied = phi(x);
    ++*evaluations;
    *gain = x;
    const double g = x - implied;
    if (!options.equivalent || std::abs(g) <= options.tolerance) return true;
    if (g > 0.0) {
      hi = x;
      g_hi = g;
      if (have_lo) g_lo *= 0.5;  // Illinois: the stale end's weight halves
    } else {
      lo = x;
      g_lo = g;
      have_lo = true;
      g_hi *= 0.5;
    }
    double next = have_lo ? (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
                          : (it == 0 ? implied : x - g * (x - x_prev) / (g - g_prev));
    if (!(next > (have_lo ? lo : 0.0) && next < hi)) next = have_lo ? 0.5 * (lo + hi) : implied;
    x_prev = x;
    g_prev = g;
    x = std::clamp(next, 1e-9, 1.0);
  }
  std::ostringstream text;
  text << "equivalent linearization of the valve saturation did not converge in "
       << options.max_iterations << " responses (gain " << x << ")";
  *why = text.str();
  return false;
}

std::array<double, 2> Rms(const std::array<double, 2>& mean_square) {
  return {std::sqrt(std::max(0.0, mean_square[0])), std::sqrt(std::max(0.0, mean_square[1]))};
}

}  // namespace

PneumaticCarSolution SolvePneumaticCar(const VehicleDesign& design,
                                       const pneumatic::LinearActuator& actuator,
                                       const PneumaticLinearization& options,
                                       const std::vector<double>& f_hz, VehicleSpectra* spectra,
                                       double* abscissa) {
  PneumaticCarSolution sol;
  auto fail = [&](const VehicleSpectra& s) {
    sol.status = s.status;
    sol.reason = s.reason;
    return sol;
  };
  // One decomposition at the small-signal gain N = 1; the valve commands at
  // any other gain follow from the recorded responses (ResponseSweep) by a
  // 2x2 solve per frequency, and the outputs from one pass at the converged
  // gain.
  VehicleDesign d = design;
  d.actuator = VehicleActuatorOf(actuator, 1.0);
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const ControlGains gains = d.Gains(m);
  const track::TrackInput track = d.MakeTrack();
  const ModalResponse modal(m, BuildClosedLoop(m, gains, d.actuator));
  *abscissa = modal.spectral_abscissa();
  if (!std::isfinite(*abscissa)) *abscissa = DesignSpectralAbscissa(d);
  if (!(*abscissa < 0.0)) return fail(UnstableSpectra(d, *abscissa));
  const bool recorded = modal.ok();
  // Per thread and kept: its vectors are reused by the next evaluation.
  thread_local ResponseSweep sweep;
  if (recorded) modal.Record(track, f_hz, &sweep);
  // Ill-conditioned modal basis: the state-space solve at every gain instead.
  OutputPsds psd;
  auto solve_at = [&](double n) {
    ComputeOutputPsds(m, gains, VehicleActuatorOf(actuator, n), track, f_hz, &psd,
                      ResponseMethod::kDirect);
    return Rms({MeanSquareLogTrapezoid(f_hz, psd.valve_psd[kFrontValveCommand]),
                MeanSquareLogTrapezoid(f_hz, psd.valve_psd[kRearValveCommand])});
  };
  auto phi = [&](double n) {
    if (recorded && n != 1.0 && sweep.transfer.empty()) modal.RecordInjections(&sweep);
    const std::array<double, 2> rms =
        recorded ? Rms(ValveCommandMeanSquares(sweep, n - 1.0)) : solve_at(n);
    sol.rms_command_in2 = rms;
    return pneumatic::SaturationEquivalentGain(actuator.options().valve.max_area,
                                               std::max(rms[0], rms[1]));
  };
  if (!SolveGain(phi, options, &sol.valve_gain, &sol.iterations, &sol.reason)) {
    sol.status = EvaluationStatus::kNotConverged;
    return sol;
  }
  const double n = sol.valve_gain;
  sol.actuator = VehicleActuatorOf(actuator, n);
  // Stability at the converged gain: the small-gain theorem on the N = 1
  // loop when it decides, else the loop's own eigenvalues. The reported
  // abscissa stays the small-signal loop's (docs/full-car-pneumatic.md).
  const bool certified = recorded && std::abs(n - 1.0) * modal.InjectionGainBound() < 1.0;
  if (n != 1.0 && !certified) {
    const double at_n = SpectralAbscissa(StateMatrix(m, gains, sol.actuator));
    if (!(at_n < 0.0)) return fail(UnstableSpectra(d, at_n));
  }
  if (recorded) {
    modal.FormPsds(sweep, n - 1.0, &psd);
    // An instantaneous valve's area is N cmd: the recorded rows hold 1 x cmd.
    if (actuator.instantaneous_valve())
      for (int k = 0; k < 2; ++k)
        for (size_t i = 0; i < f_hz.size(); ++i)
          psd.valve_psd[kFrontValveArea + k][i] = n * n * psd.valve_psd[kFrontValveCommand + k][i];
  }  // else psd holds the last solve, at n
  *spectra = SpectraFromOutputPsds(std::move(psd), f_hz);
  if (spectra->status != EvaluationStatus::kOk) return fail(*spectra);
  for (int k = 0; k < 2; ++k) {
    const size_t kk = static_cast<size_t>(k);
    const double rms_area = std::sqrt(
        std::max(0.0, MeanSquareLogTrapezoid(f_hz, spectra->valve_in2[kFrontValveArea + k])));
    sol.valve[kk] = actuator.Statistics(sol.rms_command_in2[kk], rms_area, n);
  }
  return sol;
}

void AddPneumaticMetrics(const pneumatic::LinearActuator& actuator, const PneumaticCarSolution& sol,
                         Metrics* mt) {
  constexpr double kTrucksPerCar = 2.0;  // one actuator per truck (section 4.3)
  const double n = sol.valve_gain;
  mt->Add("actuator_bandwidth_hz", actuator.BandwidthHz(n));
  mt->Add("actuator_stroke_damping_lb_s_ft", actuator.StrokeDamping(1.0, n) * 12.0);
  mt->Add("actuator_loop_damping_ratio", actuator.LoopDampingRatio(n));
  const pneumatic::ValveStatistics& front = sol.valve[0];
  const pneumatic::ValveStatistics& rear = sol.valve[1];
  mt->Add("rms_valve_area_in2",
          std::sqrt(0.5 * (front.rms_area * front.rms_area + rear.rms_area * rear.rms_area)));
  mt->Add("rms_front_valve_area_in2", front.rms_area);
  mt->Add("rms_rear_valve_area_in2", rear.rms_area);
  mt->Add("valve_saturation_fraction",
          0.5 * (front.saturation_fraction + rear.saturation_fraction));
  mt->Add("valve_equivalent_gain", n);
  mt->Add("equivalent_linearization_iterations", static_cast<double>(sol.iterations));
  // Weight flow (lbf/s) to mass flow (lbm/s), per truck.
  const pneumatic::LinearActuatorOptions& o = actuator.options();
  const double lbm_per_weight = units::kStandardGravity / o.gas.g;
  const double flow = 0.5 * (front.mean_supply_flow + rear.mean_supply_flow) * lbm_per_weight;
  mt->Add("avg_flow_lbm_s", flow);
  mt->Add("free_air_cfm", pneumatic::FreeAirFlowCfm(flow, o.gas.R, o.supply.temperature,
                                                    o.supply.exhaust_pressure));
  const pneumatic::CompressorPower power =
      pneumatic::CompressorPowerOf(flow, kTrucksPerCar, o.gas, o.supply);
  const double hp_iso = power.isothermal_hp, hp_adi = power.adiabatic_hp;
  // The adiabatic figure sizes the compressor (the thesis' upper bound, 5.5).
  mt->Add("compressor_power_hp", hp_adi);
  mt->Add("power_isothermal_hp_per_car", hp_iso);
  mt->Add("power_adiabatic_hp_per_car", hp_adi);
}

}  // namespace railopt::vehicle
