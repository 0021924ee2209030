#include <railopt/vehicle/vehicle_time_model.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <span>

#include "ensemble_contact_rate.h"
#include <railopt/core/error.h>
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/pneumatic/sizing.h>
#include <railopt/vehicle/design_limits.h>

namespace railopt::vehicle {
namespace {

using Spec = ParameterSpec;
using Result = TimeDomainCarResult;

// failure.truck: the trucks whose pneumatic actuator is in the `failure` state.
enum class FailedTrucks { kBoth, kFront, kRear };
constexpr EnumName<FailedTrucks> kFailedTrucksNames[] = {
    {FailedTrucks::kBoth, "both"}, {FailedTrucks::kFront, "front"}, {FailedTrucks::kRear, "rear"}};
constexpr std::span<const EnumName<FailedTrucks>> EnumNames(FailedTrucks) {
  return kFailedTrucksNames;
}

// A metric with a value per realization: rms metrics are pooled (the root of
// the mean of the mean squares), means averaged; both with the standard error
// of the per-realization values, NAME.std_error.
struct EnsembleMetric {
  const char* name;
  bool rms;
  double (*of)(const Result&);
  bool pneumatic = false;  // a valve or air figure: absent without a pneumatic actuator
};

const EnsembleMetric kEnsembleMetrics[] = {
    {"rms_front_accel_g", true, [](const Result& r) { return r.accel_g[0].RootMeanSquare(); }},
    {"rms_rear_accel_g", true, [](const Result& r) { return r.accel_g[1].RootMeanSquare(); }},
    {"rms_cg_accel_g", true, [](const Result& r) { return r.cg_accel_g.RootMeanSquare(); }},
    {"rms_front_stroke_in", true, [](const Result& r) { return r.stroke_in[0].RootMeanSquare(); }},
    {"rms_rear_stroke_in", true, [](const Result& r) { return r.stroke_in[1].RootMeanSquare(); }},
    {"rms_front_stroke_rate_in_s", true,
     [](const Result& r) { return r.stroke_rate_in_s[0].RootMeanSquare(); }},
    {"rms_rear_stroke_rate_in_s", true,
     [](const Result& r) { return r.stroke_rate_in_s[1].RootMeanSquare(); }},
    {"rms_front_actuator_force_lb", true,
     [](const Result& r) { return r.actuator_force_lb[0].RootMeanSquare(); }},
    {"rms_rear_actuator_force_lb", true,
     [](const Result& r) { return r.actuator_force_lb[1].RootMeanSquare(); }},
    {"iso2631_wd_rms_front_m_s2", true, [](const Result& r) { return r.wd_rms_m_s2[0]; }},
    {"iso2631_wd_rms_rear_m_s2", true, [](const Result& r) { return r.wd_rms_m_s2[1]; }},
    {"rms_front_valve_area_in2", true,
     [](const Result& r) { return r.valve_area_in2[0].RootMeanSquare(); }, true},
    {"rms_rear_valve_area_in2", true,
     [](const Result& r) { return r.valve_area_in2[1].RootMeanSquare(); }, true},
    {"avg_flow_lbm_s", false,
     [](const Result& r) {
       return 0.5 * (r.supply_flow_lbm_s[0].Mean() + r.supply_flow_lbm_s[1].Mean());
     },
     true},
};

// Rice's contact rate on the ensemble's own moments, with its standard error.
constexpr const char* kContactRate = "bumpstop_contact_rate_per_min";
constexpr const char* kContactRateError = "bumpstop_contact_rate_per_min.std_error";

// The metrics of the ensemble as a whole (no standard error but kContactRate's).
const char* const kEnsembleFigures[] = {"compressor_power_hp",
                                        "power_isothermal_hp_per_car",
                                        "peak_front_stroke_in",
                                        "peak_rear_stroke_in",
                                        "bumpstop_contacts",
                                        "bumpstop_contacts_per_min",
                                        kContactRate,
                                        "peak_actuator_force_lb",
                                        "peak_flow_lbm_s",
                                        "valve_saturation_fraction",
                                        "integrator_steps_count",
                                        "rhs_evaluations_count",
                                        "linear_part_spectral_radius_1_s"};

const std::shared_ptr<const Metrics::NameList>& TimeMetricNames() {
  static const auto names = [] {
    std::vector<std::string> n;
    for (const EnsembleMetric& m : kEnsembleMetrics) n.push_back(m.name);
    n.insert(n.end(), std::begin(kEnsembleFigures), std::end(kEnsembleFigures));
    for (const EnsembleMetric& m : kEnsembleMetrics)
      n.push_back(std::string(m.name) + ".std_error");
    n.push_back(kContactRateError);
    return Metrics::MakeNameList(n);
  }();
  return names;
}

void AddTimeSchema(ParameterSchema* s) {
  s->Add(Spec::Integer("track.seed", 1, "",
                       "seed of the first track realization (realization i uses seed + i)")
             .Range(0, 2147483647));
  s->Add(Spec::Integer("track.realizations", 4, "",
                       "track realizations in the ensemble; with one, the metrics have no "
                       "standard errors (NAME.std_error is absent)")
             .Range(1, 10000));
  s->Add(
      Spec::Real("sim.duration", "s", 60.0, "", "simulated time of each realization").Positive());
  s->Add(Spec::Real("sim.dt", "s", 0.001, "",
                    "output sample interval (the integrator's step "
                    "times sim.substeps)")
             .Positive());
  s->Add(
      Spec::Real("sim.warmup", "s", 5.0, "", "start-up transient discarded before the statistics")
          .NonNegative());
  s->Add(Spec::Choice("sim.integrator", ode::LinearPartMethod::kLawsonRk4,
                      "exponential-rk4: the car's linear part exact by its matrix exponential, "
                      "the rest by RK4 stages (Lawson); rk4: classic RK4 on everything "
                      "(reference; docs/vehicle-time.md)"));
  s->Add(Spec::Integer("sim.substeps", 1, "", "integrator steps per output sample").Range(1, 1000));
  s->Add(Spec::Choice("failure.truck", FailedTrucks::kBoth,
                      "the trucks whose pneumatic actuator is in the `failure` state"));
}

// The warm-up and duration check names the key the user set: a duration cut
// below the default warm-up names sim.duration, otherwise sim.warmup.
void CheckWarmup(const ParameterSet& p) {
  const double warmup = p.Internal("sim.warmup"), duration = p.Internal("sim.duration");
  if (warmup < duration) return;
  const bool duration_set = !p.Source("sim.duration").file.empty();
  const bool warmup_set = !p.Source("sim.warmup").file.empty();
  if (duration_set && !warmup_set)
    throw UserError(p.Source("sim.duration"), "sim.duration",
                    "must exceed sim.warmup (" + std::to_string(warmup) + " s)");
  throw UserError(p.Source("sim.warmup"), "sim.warmup",
                  "must be shorter than sim.duration (" + std::to_string(duration) + " s)");
}

}  // namespace

VehicleTimeModel::VehicleTimeModel()
    : VehicleSchemaModel([] {
        ParameterSchema s = VehicleSchema();
        AddTimeSchema(&s);
        return s;
      }()) {}

std::string_view VehicleTimeModel::description() const {
  return "the 15-DOF lateral car of the vehicle model integrated in time on synthesized track: "
         "ideal, lag or nonlinear pneumatic actuators, bump stops and failures, over an "
         "ensemble of track realizations";
}

std::vector<std::string> VehicleTimeModel::metric_names() const { return *TimeMetricNames(); }

void VehicleTimeModel::Validate(const ParameterSet& p) const {
  ValidateVehicleParameters(p, PneumaticForm::kNonlinear);
  const Actuator::Kind dynamics = p.Choice<Actuator::Kind>("actuator.dynamics");
  if (dynamics == Actuator::Kind::kMeasured)
    throw UserError(p.Source("actuator.dynamics"), "actuator.dynamics",
                    "a measured frequency response has no time-domain form; use ideal, lag1, "
                    "lag2 or pneumatic");
  if (p.Flag("model.conjugated_lag"))
    throw UserError(p.Source("model.conjugated_lag"), "model.conjugated_lag",
                    "a conjugated (non-causal) lag has no time-domain form");
  CheckWarmup(p);
  const double after_warmup = p.Internal("sim.duration") - p.Internal("sim.warmup");
  if (p.Internal("sim.dt") * 4.0 > after_warmup)
    throw UserError(
        p.Source("sim.dt"), "sim.dt",
        "must leave at least 4 samples after the warm-up (" + std::to_string(after_warmup) + " s)");
  // The spool's ds/dt = -2 pi f_v s + ... is an explicit stage: RK4's real-axis
  // stability limit 2.785 bounds 2 pi f_v h (h = sim.dt / sim.substeps).
  const double step = p.Internal("sim.dt") / static_cast<double>(p.Integer("sim.substeps"));
  const double omega_h = 2.0 * std::numbers::pi * p.Internal("valve.bandwidth_hz") * step;
  if (dynamics == Actuator::Kind::kPneumatic && omega_h > 2.785)
    throw UserError(p.Source("valve.bandwidth_hz"), "valve.bandwidth_hz",
                    "2 pi f_v h = " + std::to_string(omega_h) +
                        " exceeds 2.785, RK4's stability limit for the spool: raise "
                        "sim.substeps or lower sim.dt");
}

VehicleTimeDesign TimeDesignFromParameters(const ParameterSet& p) {
  VehicleTimeDesign d;
  d.car = DesignFromParameters(p, PneumaticForm::kNonlinear);
  if (p.Choice<Actuator::Kind>("actuator.dynamics") == Actuator::Kind::kPneumatic) {
    pneumatic::TruckActuatorOptions options = pneumatic::ReadTruckActuator(p);
    AddLineVolume(p, &options.geometry);
    const FailedTrucks failed = p.Choice<FailedTrucks>("failure.truck");
    PneumaticTrucks trucks;
    for (int k = 0; k < 2; ++k) {
      trucks.truck[k] = options;
      const bool fails =
          failed == FailedTrucks::kBoth || (failed == FailedTrucks::kFront) == (k == 0);
      if (!fails) trucks.truck[k].failure = pneumatic::Failure::kNone;
    }
    d.pneumatic = trucks;
  }
  d.sim.duration_s = p.Internal("sim.duration");
  d.sim.dt_s = p.Internal("sim.dt");
  d.sim.warmup_s = p.Internal("sim.warmup");
  d.sim.substeps = static_cast<int>(p.Integer("sim.substeps"));
  d.sim.integrator = p.Choice<ode::LinearPartMethod>("sim.integrator");
  d.sim.bumpstops.clearance_in = d.car.limits.clearance_in;
  d.sim.bumpstops.stiffness_lbf_per_in = d.car.limits.stop_stiffness_lbf_per_in;
  d.sim.trace_accel_noise_g = p.Real("sensor.accel_noise_g");
  d.seed = static_cast<std::uint64_t>(p.Integer("track.seed"));
  d.realizations = static_cast<int>(p.Integer("track.realizations"));
  return d;
}

Evaluation VehicleTimeModel::Evaluate(const ParameterSet& p, const EvaluationOptions& o) const {
  return EvaluateDesign(TimeDesignFromParameters(p), o);
}

namespace {

// The realizations, in parallel unless already inside a parallel region.
// A realization that throws is a failed run with the exception's text.
std::vector<Result> RunEnsemble(const TimeDomainCar& car, const track::TrackInput& track,
                                const VehicleTimeDesign& d, bool record_trace) {
  std::vector<Result> runs(static_cast<size_t>(d.realizations));
  const int count = d.realizations;
#pragma omp parallel for schedule(dynamic, 1) if (count > 1 && !omp_in_parallel())
  for (int i = 0; i < count; ++i) {
    Result& run = runs[static_cast<size_t>(i)];
    try {
      const TrackExcitation excitation(car.matrices(), track,
                                       car.TrackOptions(d.seed + static_cast<std::uint64_t>(i)));
      run = car.Run(excitation, record_trace && i == 0);
    } catch (const std::exception& e) {
      run.ok = false;
      run.reason = e.what();
    }
  }
  return runs;
}

// Pooled value and standard error of one metric over the runs (nullopt: the
// standard error is absent).
using StandardErrors = std::vector<std::pair<std::string, std::optional<double>>>;
void AddEnsembleMetric(const EnsembleMetric& m, const std::vector<Result>& runs, bool pneumatic,
                       Metrics* out, StandardErrors* errors) {
  const std::string error_name = std::string(m.name) + ".std_error";
  if (m.pneumatic && !pneumatic) {
    out->AddAbsent(m.name);
    errors->emplace_back(error_name, std::nullopt);
    return;
  }
  const double n = static_cast<double>(runs.size());
  double sum = 0.0, sum2 = 0.0, pooled = 0.0;
  for (const Result& r : runs) {
    const double v = m.of(r);
    sum += v;
    sum2 += v * v;
  }
  pooled = m.rms ? std::sqrt(sum2 / n) : sum / n;
  out->Add(m.name, pooled);
  if (runs.size() < 2) {  // a standard error needs two: absent, not 0
    errors->emplace_back(error_name, std::nullopt);
    return;
  }
  const double variance = std::max(0.0, (sum2 - sum * sum / n) / (n - 1.0));
  errors->emplace_back(error_name, std::sqrt(variance / n));
}

}  // namespace

namespace {

// Adds the rate; returns its standard error (NaN for one realization).
double AddEnsembleContactRate(const VehicleTimeDesign& d, const std::vector<Result>& runs,
                              Metrics* m) {
  std::vector<StrokeMoments> moments;
  for (const Result& r : runs) {
    StrokeMoments s;
    for (int k = 0; k < 2; ++k) {
      s.stroke_ms_in2[k] = std::pow(r.stroke_in[k].RootMeanSquare(), 2);
      s.rate_ms_in2_s2[k] = std::pow(r.stroke_rate_in_s[k].RootMeanSquare(), 2);
    }
    moments.push_back(s);
  }
  const EnsembleContactRate rate =
      EnsembleRiceRate(moments, d.car.limits.clearance_in, d.car.limits.curving_offset_in);
  m->Add(kContactRate, rate.rate_per_min);
  return rate.std_error_per_min;
}

// The figures of the ensemble as a whole, in kEnsembleFigures' order.
void AddEnsembleFigures(const VehicleTimeDesign& d, const TimeDomainCar& car,
                        const std::vector<Result>& runs, double avg_flow, Metrics* m,
                        double* contact_rate_error) {
  if (d.pneumatic) {
    constexpr double kTrucksPerCar = 2.0;
    const pneumatic::TruckActuatorOptions& o = d.pneumatic->truck[0];
    const pneumatic::CompressorPower power =
        pneumatic::CompressorPowerOf(avg_flow, kTrucksPerCar, o.gas, o.supply);
    m->Add("compressor_power_hp", power.adiabatic_hp);
    m->Add("power_isothermal_hp_per_car", power.isothermal_hp);
  } else {
    m->AddAbsent("compressor_power_hp");
    m->AddAbsent("power_isothermal_hp_per_car");
  }
  double stroke_front = 0, stroke_rear = 0, force = 0, flow = 0, contacts = 0, saturated = 0;
  double samples = 0, steps = 0, rhs = 0;
  for (const Result& r : runs) {
    stroke_front = std::max(stroke_front, r.stroke_in[0].PeakAbs());
    stroke_rear = std::max(stroke_rear, r.stroke_in[1].PeakAbs());
    for (int k = 0; k < 2; ++k) {
      force = std::max(force, r.actuator_force_lb[k].PeakAbs());
      flow = std::max(flow, r.supply_flow_lbm_s[k].PeakAbs());
      contacts += static_cast<double>(r.bumpstop_contacts[k]);
      saturated += static_cast<double>(r.saturated_samples[k]);
      samples += static_cast<double>(r.stroke_in[k].count());
    }
    steps += static_cast<double>(r.integration.accepted_steps);
    rhs += static_cast<double>(r.integration.rhs_evaluations);
  }
  const double n = static_cast<double>(runs.size());
  m->Add("peak_front_stroke_in", stroke_front);
  m->Add("peak_rear_stroke_in", stroke_rear);
  m->Add("bumpstop_contacts", contacts / n);
  const double minutes_kept = (d.sim.duration_s - d.sim.warmup_s) / 60.0;
  m->Add("bumpstop_contacts_per_min", contacts / (n * minutes_kept));
  *contact_rate_error = AddEnsembleContactRate(d, runs, m);
  m->Add("peak_actuator_force_lb", force);
  if (d.pneumatic) {
    m->Add("peak_flow_lbm_s", flow);
  } else {
    m->AddAbsent("peak_flow_lbm_s");
  }
  // A bang-bang valve has no area command to saturate.
  if (d.pneumatic && d.pneumatic->truck[0].valve.kind == pneumatic::ValveKind::kSpool) {
    m->Add("valve_saturation_fraction", saturated / samples);
  } else {
    m->AddAbsent("valve_saturation_fraction");
  }
  m->Add("integrator_steps_count", steps / n);
  m->Add("rhs_evaluations_count", rhs / n);
  m->Add("linear_part_spectral_radius_1_s", car.LinearPartSpectralRadius());
}

}  // namespace

Evaluation VehicleTimeModel::EvaluateDesign(const VehicleTimeDesign& d,
                                            const EvaluationOptions& options) {
  std::string why;
  if (!d.car.vehicle.IsValid(&why) || !d.sim.IsValid(&why) || d.realizations < 1)
    return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign,
                               why.empty() ? "realizations must be >= 1" : why);
  std::optional<TimeDomainCar> car;
  try {
    car.emplace(d.car, d.pneumatic, d.sim);
  } catch (const UserError& e) {
    return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, e.what());
  }
  std::vector<Result> runs = RunEnsemble(*car, d.car.MakeTrack(), d, options.record_tables);
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].ok) continue;
    const EvaluationStatus status = runs[i].infeasible ? EvaluationStatus::kInfeasibleDesign
                                                       : EvaluationStatus::kIntegratorFailure;
    return Evaluation::Failure(status,
                               "track seed " + std::to_string(d.seed + i) + ": " + runs[i].reason);
  }
  Evaluation ev;
  ev.metrics = Metrics(TimeMetricNames());
  StandardErrors errors;
  for (const EnsembleMetric& m : kEnsembleMetrics)
    AddEnsembleMetric(m, runs, d.pneumatic.has_value(), &ev.metrics, &errors);
  double contact_rate_error = 0.0;
  AddEnsembleFigures(d, *car, runs, ev.metrics.Get("avg_flow_lbm_s"), &ev.metrics,
                     &contact_rate_error);
  for (const auto& [name, value] : errors) {
    if (value) {
      ev.metrics.Add(name, *value);
    } else {
      ev.metrics.AddAbsent(name);
    }
  }
  if (runs.size() < 2) {
    ev.metrics.AddAbsent(kContactRateError);  // NaN: one realization has no spread
  } else {
    ev.metrics.Add(kContactRateError, contact_rate_error);
  }
  if (options.record_tables) {
    Table trace;
    trace.name = "trace";
    trace.columns = runs.front().trace.columns;
    trace.data = std::move(runs.front().trace.data);
    ev.tables.push_back(std::move(trace));
  }
  return ev;
}

}  // namespace railopt::vehicle
