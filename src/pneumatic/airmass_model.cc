// Model "airmass": AIRMASS.FOR's single-mass vehicle (section 4.5c) behind the
// Model interface, with the keys and metrics its study files and reproduction
// tables are written against.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <string>
#include <string_view>

#include "linear_single_mass.h"
#include "model_common.h"
#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/pneumatic_models.h>
#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/sizing.h>

namespace railopt::pneumatic {
namespace {

using Spec = ParameterSpec;

const char* const kMetricNames[] = {"rms_displacement_in",
                                    "mean_displacement_in",
                                    "peak_displacement_in",
                                    "rms_truck_displacement_in",
                                    "rms_stroke_in",
                                    "mean_stroke_in",
                                    "peak_stroke_in",
                                    "rms_stroke_velocity_in_s",
                                    "rms_force_lb",
                                    "mean_force_lb",
                                    "peak_force_lb",
                                    "rms_desired_force_lb",
                                    "rms_aeff_in2",
                                    "peak_aeff_in2",
                                    "avg_flow_lbm_s",
                                    "peak_flow_lbm_s",
                                    "avg_flow_cfm",
                                    "avg_flow_cfm_per_car",
                                    "rms_accel_g",
                                    "peak_accel_g",
                                    "mean_pressure_a_psia",
                                    "mean_pressure_b_psia",
                                    "power_isothermal_hp_per_car",
                                    "power_adiabatic_hp_per_car",
                                    "power_isothermal_kw_per_car",
                                    "power_adiabatic_kw_per_car",
                                    "integrator_steps_count",
                                    "integrator_rejected_steps_count",
                                    "rhs_evaluations_count"};

// The valve, air and chamber figures: absent for the passive and ideal
// actuators, which have none.
const std::string_view kAirMetricNames[] = {"rms_aeff_in2",
                                            "peak_aeff_in2",
                                            "avg_flow_lbm_s",
                                            "peak_flow_lbm_s",
                                            "avg_flow_cfm",
                                            "avg_flow_cfm_per_car",
                                            "mean_pressure_a_psia",
                                            "mean_pressure_b_psia",
                                            "power_isothermal_hp_per_car",
                                            "power_adiabatic_hp_per_car",
                                            "power_isothermal_kw_per_car",
                                            "power_adiabatic_kw_per_car"};

// The declared metric list, shared by every evaluation's Metrics (they report
// it in this order).
const std::shared_ptr<const Metrics::NameList>& MetricNames() {
  static const auto names =
      Metrics::MakeNameList({std::begin(kMetricNames), std::end(kMetricNames)});
  return names;
}

ParameterSchema BuildSchema() {
  ParameterSchema s;
  s.Add(Spec::Choice("actuator.mode", internal::AirmassMode::kPneumatic,
                     "actuator model (section 4.5c, Table 4.5.4); pneumatic-linear: the pneumatic "
                     "actuator linearized about its operating point at small signal (spool valve, "
                     "no saturation; src/pneumatic/linear_single_mass.h)"));
  internal::AddActuatorSchema(&s);
  internal::AddValveSchema(&s, 1.0);
  s.Add(Spec::Real("vehicle.mc", "slug", 1200.0, "M_c",
                   "half-carbody mass (Table 4.5.3; AIRMASS.FOR's MC = 100 lbf-s^2/in)")
            .Positive());
  s.Add(
      Spec::Real("vehicle.ksy", "lb/in", 2500.0, "k_sy", "passive lateral stiffness (Table 4.5.3)")
          .NonNegative());
  s.Add(Spec::Real("vehicle.csy", "lb-s/in", 200.0, "c_sy", "passive lateral damping (Table 4.5.3)")
            .NonNegative());
  s.Add(Spec::Integer("vehicle.trucks_per_car", 2, "", "trucks (actuators) per car, for power")
            .Range(1, 16));
  s.Add(Spec::Real("control.cv", "lb-s/in", -750.0, "C_v",
                   "velocity feedback, F_des = C_v v_c + C_a a_c (Table 4.5.3, KD(2))"));
  s.Add(Spec::Real("control.ca", "lb-s^2/in", -33.3, "C_a",
                   "acceleration feedback (Table 4.5.3, KD(3))"));
  static const double kAmp[] = {0.4182, 0.3146, 0.2911, 0.4355, 0.0791, 0.0134};
  static const double kFreq[] = {0.315, 0.630, 1.26, 2.52, 5.04, 10.08};
  static const double kPhase[] = {1.0, 4.0, 3.0, 6.0, 2.0, 0.0};
  s.Add(Spec::Real("input.scale", "", 1.0, "", "factor on the six sine amplitudes (section 5.7)")
            .NonNegative());
  for (int j = 0; j < 6; ++j) {
    const std::string n = std::to_string(j + 1);
    s.Add(Spec::Real("input.amplitude_" + n, "in", kAmp[j], "Y_t" + n,
                     "peak truck displacement of sine " + n + " (section 4.5c)")
              .NonNegative());
    s.Add(Spec::Real("input.frequency_" + n, "Hz", kFreq[j], "Freq" + n,
                     "frequency of sine " + n + " (section 4.5c)")
              .NonNegative());
    s.Add(Spec::Real("input.phase_" + n, "rad", kPhase[j], "", "phase of sine " + n));
  }
  internal::AddGasSchema(&s);
  internal::AddSupplySchema(&s);
  internal::AddSimSchema(&s, 6.3, 0.0005);
  s.Add(Spec::Real("sim.peak_after", "s", 0.05, "",
                   "peaks are taken over t >= this (the t = 0 start-up spike excluded)")
            .NonNegative());
  return s;
}

class AirmassModel final : public Model {
 public:
  AirmassModel() : schema_(BuildSchema()) {}
  std::string_view name() const override { return "airmass"; }
  std::string_view description() const override {
    return "single-mass active vehicle with passive, ideal, pneumatic or linearized pneumatic "
           "actuator (AIRMASS.FOR)";
  }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override { return *MetricNames(); }
  bool ComputesMetric(const ParameterSet& p, std::string_view metric,
                      MetricRequirement* needed) const override {
    const auto mode = p.Choice<internal::AirmassMode>("actuator.mode");
    if (mode == internal::AirmassMode::kPneumatic ||
        mode == internal::AirmassMode::kPneumaticLinear ||
        std::find(std::begin(kAirMetricNames), std::end(kAirMetricNames), metric) ==
            std::end(kAirMetricNames))
      return true;
    if (needed)
      *needed = {"actuator.mode", "actuator.mode = \"pneumatic\" or \"pneumatic-linear\""};
    return false;
  }
  void Validate(const ParameterSet& p) const override {
    internal::ValidateCommon(p);
    const internal::AirmassMode mode = p.Choice<internal::AirmassMode>("actuator.mode");
    if (mode == internal::AirmassMode::kIdeal &&
        std::abs(1.0 - p.Internal("control.ca") / p.Internal("vehicle.mc")) < 1e-9) {
      throw UserError(p.Source("control.ca"), "control.ca",
                      "equal to the mass: the ideal force loop is singular");
    }
    if (mode == internal::AirmassMode::kPneumaticLinear) {
      if (p.Choice<ValveKind>("valve.kind") != ValveKind::kSpool) {
        throw UserError(p.Source("valve.kind"), "valve.kind",
                        "actuator.mode pneumatic-linear needs a spool valve");
      }
      const Failure failure = internal::ReadFailure(p);
      if (failure != Failure::kNone && failure != Failure::kZeroCommand) {
        throw UserError(p.Source("failure"), "failure",
                        "actuator.mode pneumatic-linear has no failure state but zero-command");
      }
      // The realization's spool pole -2 pi f_v under a fixed-step RK4: the same
      // stability limit as the nonlinear spool (internal::ValidateCommon).
      const double omega_dt =
          2.0 * std::numbers::pi * p.Internal("valve.bandwidth_hz") * p.Internal("sim.dt");
      if (internal::ReadIntegrator(p) != IntegratorKind::kAdaptive && omega_dt > 2.785) {
        throw UserError(p.Source("valve.bandwidth_hz"), "valve.bandwidth_hz",
                        "2 pi f_v sim.dt = " + std::to_string(omega_dt) +
                            " exceeds 2.785, the fixed-step RK4's stability limit for the "
                            "spool's first-order response: reduce sim.dt or use "
                            "sim.integrator = \"adaptive\"");
      }
    }
    if (p.Internal("sim.peak_after") >= p.Internal("sim.duration")) {
      throw UserError(p.Source("sim.peak_after"), "sim.peak_after", "must be below sim.duration");
    }
  }
  Evaluation Evaluate(const ParameterSet& p, const EvaluationOptions& eo) const override {
    SingleMassOptions o = Options(p);
    o.record_trace = eo.record_tables;
    const bool linear =
        p.Choice<internal::AirmassMode>("actuator.mode") == internal::AirmassMode::kPneumaticLinear;
    std::string error;
    if (!(linear ? IsValidLinearSingleMass(o, &error) : o.IsValid(&error)))
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, error);
    const SingleMassResult r = linear ? SimulateLinearSingleMass(o) : SimulateSingleMass(o);
    if (!r.ok) return internal::FailureOf(r);
    Evaluation e;
    e.metrics = Metrics(MetricNames());  // reported in the declared order
    Metrics& m = e.metrics;
    auto add_air = [&m, air = o.mode == ActuatorMode::kPneumatic](const char* name, double value) {
      if (air) {
        m.Add(name, value);
      } else {
        m.AddAbsent(name);
      }
    };
    m.Add("rms_displacement_in", r.carbody_displacement.Rms());
    m.Add("mean_displacement_in", r.carbody_displacement.Mean());
    m.Add("peak_displacement_in", r.carbody_displacement.PeakAbs());
    m.Add("rms_truck_displacement_in", r.truck_displacement.Rms());
    m.Add("rms_stroke_in", r.stroke.Rms());
    m.Add("mean_stroke_in", r.stroke.Mean());
    m.Add("peak_stroke_in", r.settled_stroke.PeakAbs());
    m.Add("rms_stroke_velocity_in_s", r.stroke_velocity.Rms());
    m.Add("rms_force_lb", r.force.Rms());
    m.Add("mean_force_lb", r.force.Mean());
    m.Add("peak_force_lb", r.settled_force.PeakAbs());
    m.Add("rms_desired_force_lb", r.desired_force.Rms());
    add_air("rms_aeff_in2", r.area.Rms());
    add_air("peak_aeff_in2", r.settled_area.PeakAbs());
    const double flow = r.supply_flow.Mean();
    add_air("avg_flow_lbm_s", flow);
    add_air("peak_flow_lbm_s", r.settled_flow.PeakAbs());
    const double trucks = static_cast<double>(p.Integer("vehicle.trucks_per_car"));
    const double cfm =
        FreeAirFlowCfm(flow, o.gas.R, o.supply.temperature, o.supply.exhaust_pressure);
    add_air("avg_flow_cfm", cfm);
    add_air("avg_flow_cfm_per_car", cfm * trucks);
    m.Add("rms_accel_g", r.accel.Rms());
    m.Add("peak_accel_g", r.settled_accel.PeakAbs());
    add_air("mean_pressure_a_psia", r.pressure_a.Mean());
    add_air("mean_pressure_b_psia", r.pressure_b.Mean());
    // eqs 4.4.16-4.4.18: compressor from ambient (P_e, T_s) to P_s, per car.
    const CompressorPower power = CompressorPowerOf(flow, trucks, o.gas, o.supply);
    const double hp_iso = power.isothermal_hp, hp_adi = power.adiabatic_hp;
    add_air("power_isothermal_hp_per_car", hp_iso);
    add_air("power_adiabatic_hp_per_car", hp_adi);
    const double kw_per_hp = units::kInLbfPerSecPerHp / units::kInLbfPerSecPerKw;
    add_air("power_isothermal_kw_per_car", hp_iso * kw_per_hp);
    add_air("power_adiabatic_kw_per_car", hp_adi * kw_per_hp);
    internal::AddIntegratorMetrics(r.integration, &m);
    std::string bad;
    if (!m.AllFinite(&bad))
      return Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");
    if (eo.record_tables) e.tables.push_back(internal::MakeTable("trace", r.trace));
    return e;
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<AirmassModel>(); }

  SingleMassOptions Options(const ParameterSet& p) const {
    SingleMassOptions o;
    // "pneumatic-linear" reads as the pneumatic mode (the actuator keys all apply);
    // Evaluate runs it with SimulateLinearSingleMass.
    switch (p.Choice<internal::AirmassMode>("actuator.mode")) {
      case internal::AirmassMode::kPassive:
        o.mode = ActuatorMode::kPassive;
        break;
      case internal::AirmassMode::kIdeal:
        o.mode = ActuatorMode::kIdeal;
        break;
      case internal::AirmassMode::kPneumatic:
      case internal::AirmassMode::kPneumaticLinear:
        o.mode = ActuatorMode::kPneumatic;
        break;
    }
    o.mass = p.Internal("vehicle.mc");
    o.stiffness = p.Internal("vehicle.ksy");
    o.damping = p.Internal("vehicle.csy");
    // The passive vehicle: the thesis zeroes C_v, C_a and the actuator constants.
    o.cv = o.mode == ActuatorMode::kPassive ? 0.0 : p.Internal("control.cv");
    o.ca = o.mode == ActuatorMode::kPassive ? 0.0 : p.Internal("control.ca");
    internal::ReadActuatorCommon(p, &o);
    o.input.scale = p.Real("input.scale");
    for (int j = 0; j < 6; ++j) {
      const std::string n = std::to_string(j + 1);
      o.input.amplitude[j] = p.Internal("input.amplitude_" + n);
      o.input.frequency[j] = p.Internal("input.frequency_" + n);
      o.input.phase[j] = p.Real("input.phase_" + n);
    }
    o.input.fortran_pi = p.Flag("sim.fortran_pi");
    o.duration = p.Internal("sim.duration");
    o.dt = p.Internal("sim.dt");
    o.peak_after = p.Internal("sim.peak_after");
    o.integrator = internal::ReadIntegrator(p);
    o.adaptive = internal::ReadAdaptive(p);
    o.record_trace = false;
    return o;
  }

 private:
  ParameterSchema schema_;
};

}  // namespace

std::unique_ptr<Model> MakeAirmassModel() { return std::make_unique<AirmassModel>(); }

}  // namespace railopt::pneumatic
