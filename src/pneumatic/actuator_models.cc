// Models "valve-step" (VALVE.FOR, appendix C) and "stroke-disturbance"
// (STROKE.FOR, appendix D): the valve-actuator assembly of section 4.5b.
#include <cmath>
#include <string>

#include "model_common.h"
#include <railopt/core/error.h>
#include <railopt/pneumatic/pneumatic_models.h>
#include <railopt/pneumatic/valve_actuator.h>

namespace railopt::pneumatic {
namespace {

using Spec = ParameterSpec;

ParameterSchema CommonSchema(double duration) {
  ParameterSchema s;
  internal::AddActuatorSchema(&s);
  internal::AddValveSchema(&s, 10.0);
  internal::AddGasSchema(&s);
  internal::AddSupplySchema(&s);
  internal::AddSimSchema(&s, duration, 0.0005);
  return s;
}

ValveActuatorOptions CommonOptions(const ParameterSet& p) {
  ValveActuatorOptions o;
  internal::ReadActuatorCommon(p, &o);
  o.fortran_pi = p.Flag("sim.fortran_pi");
  o.duration = p.Internal("sim.duration");
  o.dt = p.Internal("sim.dt");
  o.integrator = internal::ReadIntegrator(p);
  o.adaptive = internal::ReadAdaptive(p);
  return o;
}

// What the two models share: the keys (each adds its own), the options read
// from them, the run and its failures, the integrator metrics and the trace. A
// model sets its inputs (Configure) and adds its figures (AddMetrics).
class ValveActuatorModel : public Model {
 public:
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  void Validate(const ParameterSet& p) const override { internal::ValidateCommon(p); }
  Evaluation Evaluate(const ParameterSet& p, const EvaluationOptions& eo) const final {
    ValveActuatorOptions o = CommonOptions(p);
    Configure(p, &o);
    o.record_trace = eo.record_tables;
    std::string error;
    if (!o.IsValid(&error)) return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, error);
    const ValveActuatorResult r = SimulateValveActuator(o);
    if (!r.ok) return internal::FailureOf(r);
    Evaluation e;
    if (!AddMetrics(o, r, &e.metrics, &error))
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, error);
    internal::AddIntegratorMetrics(r.integration, &e.metrics);
    if (eo.record_tables) e.tables.push_back(internal::MakeTable("trace", r.trace));
    return e;
  }

 protected:
  // sim.duration defaults to `duration` (s).
  explicit ValveActuatorModel(double duration) : schema_(CommonSchema(duration)) {}
  // The model's own inputs, from its keys.
  virtual void Configure(const ParameterSet& p, ValveActuatorOptions* o) const = 0;
  // False, with the reason, for a run that ended without the model's figures.
  virtual bool AddMetrics(const ValveActuatorOptions& o, const ValveActuatorResult& r, Metrics* m,
                          std::string* why) const = 0;

  ParameterSchema schema_;
};

class ValveStepModel final : public ValveActuatorModel {
 public:
  ValveStepModel() : ValveActuatorModel(0.5) {
    schema_.Add(Spec::Real("step.force", "lbf", 1414.0, "F_p",
                           "desired-force step at t = 0 (Figures 4.5.2a-b: 1414 and 3000 lb)"));
    schema_.Add(Spec::Real("step.rise_fraction", "", 0.95, "",
                           "rise time measured to this fraction of the step (section 4.5b)")
                    .Range(0.01, 0.99));
  }
  std::string_view name() const override { return "valve-step"; }
  std::string_view description() const override {
    return "valve-actuator force step response, no stroke (VALVE.FOR)";
  }
  std::vector<std::string> metric_names() const override {
    return {"rise_time_s",
            "equivalent_bandwidth_hz",
            "final_force_lb",
            "peak_force_lb",
            "peak_aeff_in2",
            "peak_flow_lbm_s",
            "integrator_steps_count",
            "integrator_rejected_steps_count",
            "rhs_evaluations_count"};
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<ValveStepModel>(); }

 private:
  void Configure(const ParameterSet& p, ValveActuatorOptions* o) const override {
    // VALVE.FOR: no stroke (Apa = Apb = Apo, Va = Vb = Vo).
    o->stroke_velocity = 0.0;
    o->desired_force = p.Internal("step.force");
    o->desired_frequency = 0.0;
    o->rise_fraction = p.Real("step.rise_fraction");
  }
  bool AddMetrics(const ValveActuatorOptions& o, const ValveActuatorResult& r, Metrics* m,
                  std::string* why) const override {
    if (r.rise_time < 0.0) {
      *why = "force never reached the rise fraction within sim.duration";
      return false;
    }
    m->Add("rise_time_s", r.rise_time);
    // First-order equivalent: t_95 = 3 tau, bandwidth 1/tau (section 4.5b).
    const double tau = r.rise_time / -std::log(1.0 - o.rise_fraction);
    m->Add("equivalent_bandwidth_hz", 1.0 / (2.0 * 3.14159265358979 * tau));
    m->Add("final_force_lb", r.final_force);
    m->Add("peak_force_lb", r.force.PeakAbs());
    m->Add("peak_aeff_in2", r.area.PeakAbs());
    m->Add("peak_flow_lbm_s", r.supply_flow.PeakAbs());
    return true;
  }
};

class StrokeDisturbanceModel final : public ValveActuatorModel {
 public:
  StrokeDisturbanceModel() : ValveActuatorModel(3.0) {
    schema_.Add(Spec::Real("stroke.amplitude", "in", 0.7071, "",
                           "peak stroke; V_p = amplitude x 2 pi f (Table 4.5.2)")
                    .NonNegative());
    schema_.Add(Spec::Real("stroke.frequency", "Hz", 1.0, "Freq", "stroke frequency (Table 4.5.2)")
                    .Positive());
    schema_.Add(Spec::Real("stroke.desired_force", "lbf", 0.0, "F_p",
                           "constant desired force (0 in section 4.5b)"));
  }
  std::string_view name() const override { return "stroke-disturbance"; }
  std::string_view description() const override {
    return "valve-actuator response to a sinusoidal stroke (STROKE.FOR)";
  }
  std::vector<std::string> metric_names() const override {
    return {"rms_stroke_in",
            "rms_stroke_velocity_in_s",
            "peak_force_lb",
            "rms_force_lb",
            "rms_aeff_in2",
            "peak_aeff_in2",
            "peak_flow_lbm_s",
            "avg_flow_lbm_s",
            "equivalent_damping_lb_s_ft",
            "integrator_steps_count",
            "integrator_rejected_steps_count",
            "rhs_evaluations_count"};
  }
  bool ComputesMetric(const ParameterSet& p, std::string_view metric,
                      MetricRequirement* needed) const override {
    if (metric != "equivalent_damping_lb_s_ft" || p.Real("stroke.amplitude") > 0.0) return true;
    if (needed) *needed = {"stroke.amplitude", "stroke.amplitude > 0"};
    return false;
  }
  std::unique_ptr<Model> Clone() const override {
    return std::make_unique<StrokeDisturbanceModel>();
  }

 private:
  void Configure(const ParameterSet& p, ValveActuatorOptions* o) const override {
    const double pi = o->fortran_pi ? 3.14 : 3.14159265358979;
    o->stroke_frequency = p.Internal("stroke.frequency");
    o->stroke_velocity = p.Internal("stroke.amplitude") * 2.0 * pi * o->stroke_frequency;
    o->desired_force = p.Internal("stroke.desired_force");
    o->desired_frequency = 0.0;
  }
  bool AddMetrics(const ValveActuatorOptions& o, const ValveActuatorResult& r, Metrics* m,
                  std::string*) const override {
    m->Add("rms_stroke_in", r.stroke.Rms());
    m->Add("rms_stroke_velocity_in_s", r.stroke_velocity.Rms());
    m->Add("peak_force_lb", r.force.PeakAbs());
    m->Add("rms_force_lb", r.force.Rms());
    m->Add("rms_aeff_in2", r.area.Rms());
    m->Add("peak_aeff_in2", r.area.PeakAbs());
    m->Add("peak_flow_lbm_s", r.supply_flow.PeakAbs());
    m->Add("avg_flow_lbm_s", r.supply_flow.Mean());
    // Force nearly proportional to, and 180 deg out of phase with, the velocity
    // (section 4.5b): the ratio of peaks is an equivalent damping, lb-s/ft;
    // absent without a stroke.
    if (o.stroke_velocity > 0.0) {
      m->Add("equivalent_damping_lb_s_ft", r.force.PeakAbs() / o.stroke_velocity * 12.0);
    } else {
      m->AddAbsent("equivalent_damping_lb_s_ft");
    }
    return true;
  }
};

}  // namespace

std::unique_ptr<Model> MakeValveStepModel() { return std::make_unique<ValveStepModel>(); }
std::unique_ptr<Model> MakeStrokeDisturbanceModel() {
  return std::make_unique<StrokeDisturbanceModel>();
}

}  // namespace railopt::pneumatic
