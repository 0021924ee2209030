// The schema of the `vehicle` and `modes` models (VehicleSchema()): the
// Table 3.4.1 car, the wheel/rail contact, speed and track, the ride
// controller and its sensor chain, the actuator, the solver and the model's
// diagnostic options.
#include <string>

#include "vehicle_model_internal.h"
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/vehicle/design_limits.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace internal {
namespace {

const VehicleKey kVehicleKeys[] = {
    {"vehicle.a11", "", 0.05, "a_11", "wheelset roll coefficient", &VehicleParameters::a11, false},
    {"vehicle.delta0", "", 0.05, "delta_o", "centred contact angle", &VehicleParameters::delta0,
     false},
    {"vehicle.delta", "", 0.0, "Delta", "contact angle difference", &VehicleParameters::delta,
     false},
    {"vehicle.f11", "lb", 2.12e6, "f_11", "lateral creep coefficient", &VehicleParameters::f11,
     true},
    {"vehicle.f12", "ft-lb", 17500, "f_12", "lateral/spin creep coefficient",
     &VehicleParameters::f12, false},
    {"vehicle.f22", "ft^2-lb", 160, "f_22", "spin creep coefficient", &VehicleParameters::f22,
     false},
    {"vehicle.f33", "lb", 2.30e6, "f_33", "longitudinal creep coefficient", &VehicleParameters::f33,
     true},
    {"vehicle.a", "ft", 2.35, "a", "half track gauge", &VehicleParameters::a, true},
    {"vehicle.n", "lb", 26100, "N", "load per wheelset", &VehicleParameters::n_load, false},
    {"vehicle.conicity", "", 0.05, "lambda", "wheel conicity", &VehicleParameters::conicity, true},
    {"vehicle.mw", "slug", 106.8, "M_w", "wheelset mass", &VehicleParameters::mw, true},
    {"vehicle.iwx", "slug-ft^2", 500, "I_wx", "wheelset roll inertia (not used: roll is kinematic)",
     &VehicleParameters::iwx, false},
    {"vehicle.iwy", "slug-ft^2", 100, "I_wy", "wheelset pitch inertia (gyroscopic terms)",
     &VehicleParameters::iwy, false},
    {"vehicle.iwz", "slug-ft^2", 500, "I_wz", "wheelset yaw inertia", &VehicleParameters::iwz,
     true},
    {"vehicle.r0", "ft", 1.5, "R_o", "centred rolling radius", &VehicleParameters::r0, true},
    {"vehicle.dp", "ft", 1.9, "d_p", "half lateral spacing of primary springs",
     &VehicleParameters::dp, false},
    {"vehicle.b", "ft", 4.25, "b", "half wheelbase", &VehicleParameters::b, true},
    {"vehicle.htp", "ft", 0.35, "h_tp", "truck cg to primary lateral springs (below)",
     &VehicleParameters::htp, false},
    {"vehicle.hts", "ft", 1.33, "h_ts", "truck cg to secondary lateral springs (above)",
     &VehicleParameters::hts, false},
    {"vehicle.itz", "slug-ft^2", 2108, "I_tz", "truck yaw inertia", &VehicleParameters::itz, true},
    {"vehicle.mt", "slug", 212, "M_t", "truck frame mass", &VehicleParameters::mt, true},
    {"vehicle.ds", "ft", 3.75, "d_s", "half lateral spacing of secondary springs",
     &VehicleParameters::ds, false},
    {"vehicle.hcs", "ft", 3.1, "h_cs", "carbody cg to secondary lateral springs (below)",
     &VehicleParameters::hcs, false},
    {"vehicle.ls", "ft", 30, "l_s", "half truck-centre spacing", &VehicleParameters::ls, true},
    {"vehicle.w", "lb", 77433, "W", "carbody weight (roll gravity term)", &VehicleParameters::w,
     false},
    {"vehicle.icz", "slug-ft^2", 1.483e6, "I_cz", "carbody yaw inertia", &VehicleParameters::icz,
     true},
    {"vehicle.icx", "slug-ft^2", 64193, "I_cx", "carbody roll inertia", &VehicleParameters::icx,
     true},
    {"vehicle.mc", "slug", 2405, "M_c", "carbody mass", &VehicleParameters::mc, true},
    {"vehicle.kpy", "lb/ft", 200000, "k_py", "primary lateral stiffness (4 per truck)",
     &VehicleParameters::kpy, false},
    {"vehicle.kpx", "lb/ft", 380000, "k_px", "primary longitudinal stiffness (4 per truck)",
     &VehicleParameters::kpx, false},
    {"vehicle.cpy", "lb-s/ft", 800, "c_py", "primary lateral damping (4 per truck)",
     &VehicleParameters::cpy, false},
    {"vehicle.cpx", "lb-s/ft", 1520, "c_px", "primary longitudinal damping (4 per truck)",
     &VehicleParameters::cpx, false},
    {"vehicle.ksy", "lb/ft", 15000, "k_sy", "secondary lateral stiffness (2 per truck)",
     &VehicleParameters::ksy, false},
    {"vehicle.kz", "lb/ft", 19000, "k_z", "secondary vertical stiffness (2 per truck)",
     &VehicleParameters::kz, false},
    {"vehicle.kspsi", "ft-lb/rad", 1.0e6, "k_spsi", "secondary yaw stiffness (1 per truck)",
     &VehicleParameters::kspsi, false},
    {"vehicle.csy", "lb-s/ft", 1200, "c_sy", "secondary lateral damping (2 per truck)",
     &VehicleParameters::csy, false},
    {"vehicle.csz", "lb-s/ft", 1700, "c_sz", "secondary vertical damping (2 per truck)",
     &VehicleParameters::csz, false},
    {"vehicle.cspsi", "ft-lb-s/rad", 4000, "c_spsi",
     "secondary yaw damping (1 per truck; printed unit lb/(ft/s) is a slip)",
     &VehicleParameters::cspsi, false},
    {"vehicle.passenger_x", "ft", 30, "x", "passenger points at +-x from the cg",
     &VehicleParameters::passenger_x, false},
    {"vehicle.passenger_z", "ft", 3.75, "z",
     "passenger points z below the cg (downward, the sense of h_cs)",
     &VehicleParameters::passenger_z, false},
};

}  // namespace

std::span<const VehicleKey> VehicleKeys() { return kVehicleKeys; }

}  // namespace internal

namespace {

// vehicle.*: the Table 3.4.1 car.
void AddVehicleTableSchema(ParameterSchema* s) {
  for (const internal::VehicleKey& k : internal::VehicleKeys()) {
    ParameterSpec spec = ParameterSpec::Real(k.key, k.unit, k.default_value, k.symbol,
                                             std::string(k.description) + " (Table 3.4.1)");
    if (std::string(k.key) == "vehicle.passenger_x" ||
        std::string(k.key) == "vehicle.passenger_z") {
      // any finite value
    } else if (k.positive) {
      spec.Positive();
    } else {
      spec.NonNegative();
    }
    s->Add(spec);
  }
}

// wheelrail.*: the conicity from a measured wheel/rail contact.
void AddWheelRailSchema(ParameterSchema* s) {
  s->Add(ParameterSpec::Path("wheelrail.profile_file",
                             "wheel/rail contact data CSV (the profile study's data: "
                             "wheelset_displacement_in, rolling radii; docs/signal.md "
                             "\"Conicity\"); when set, vehicle.conicity is its effective "
                             "conicity (eq 2.3.1) fitted over +-wheelrail.amplitude, in place "
                             "of vehicle.conicity"));
  s->Add(ParameterSpec::Real("wheelrail.amplitude", "in", 0.25, "",
                             "tread range of the conicity fit of wheelrail.profile_file "
                             "(the profile study's amplitude_in)")
             .Positive());
}

// track.*: the FRA class or a measured PSD, its roughness and contact filter.
void AddTrackSchema(ParameterSchema* s) {
  s->Add(ParameterSpec::Choice("track.kind", internal::TrackKind::kFra,
                               "fra: the analytic PSDs of track.class (eqs 3.4.6-3.4.7); "
                               "measured: the spatial PSD table of track.file"));
  s->Add(ParameterSpec::Integer("track.class", 6, "", "FRA track class 1..6 (eqs 3.4.6-3.4.7)")
             .Range(1, 6));
  s->Add(ParameterSpec::Path("track.file",
                             "measured spatial PSD CSV (track.kind = measured): header "
                             "wavenumber_rad_per_ft (or wavelength_ft), "
                             "alignment_in2_per_rad_per_ft, crosslevel_in2_per_rad_per_ft"));
  s->Add(ParameterSpec::Real("track.scale", "", 1.0, "",
                             "roughness factor on both track PSDs (1 = the class)")
             .NonNegative());
  s->Add(ParameterSpec::Real("track.min_wavelength_ft", "ft", 0.0, "",
                             "contact-patch filter: both track PSDs roll off as 1 / (1 + "
                             "(lambda_min / lambda)^4) below this wavelength (half power at "
                             "it; 0: off, the class PSD extrapolated)")
             .NonNegative());
}

// control.* and sensor.*: the local ride controller of section 3.2 and its
// accelerometers' filter, noise, sampling and delay.
void AddControlSchema(ParameterSchema* s) {
  s->Add(ParameterSpec::Choice("control.law", internal::ControlLaw::kPassive,
                               "passive, or the local ride controller of section 3.2"));
  s->Add(ParameterSpec::Real("control.cv", "lb-s/ft", 9000.0, "C_v",
                             "local controller velocity gain, per truck (Table 3.4.2)"));
  s->Add(ParameterSpec::Real("control.ca", "lb-s^2/ft", 400.0, "C_a",
                             "local controller acceleration gain, per truck (Table 3.4.2)"));
  s->Add(ParameterSpec::Real("sensor.filter_hz", "Hz", 0.0, "",
                             "the carbody accelerometers' Butterworth anti-alias filter, -3 dB "
                             "frequency (0: none; docs/vehicle.md \"Sensor and sampled "
                             "controller\")")
             .NonNegative());
  s->Add(ParameterSpec::Integer("sensor.filter_order", 2, "", "poles of sensor.filter_hz's filter")
             .Range(1, 8));
  s->Add(ParameterSpec::Real("sensor.accel_noise_g", "g", 0.0, "",
                             "the carbody accelerometers' white noise, rms over the sensor band "
                             "(sensor.filter_hz, else solver.f_max_hz), independent per truck: fed "
                             "back through the ride controller (and, in vehicle-time, added to the "
                             "trace's accelerations)")
             .NonNegative());
  s->Add(ParameterSpec::Real("control.sample_hz", "Hz", 0.0, "",
                             "the ride controller's sampling rate, with a zero-order hold (0: a "
                             "continuous controller)")
             .NonNegative());
  s->Add(ParameterSpec::Real("control.delay_ms", "ms", 0.0, "",
                             "the ride controller's computation delay")
             .NonNegative());
}

// actuator.*: the actuator dynamics of section 3.3 (the pneumatic actuator's
// own keys are pneumatic::AddLinearActuatorSchema's).
void AddActuatorDynamicsSchema(ParameterSchema* s) {
  s->Add(ParameterSpec::Choice("actuator.dynamics", Actuator::Kind::kIdeal,
                               "actuator dynamics of section 3.3 (a causal lag acts on the "
                               "whole command); measured: the response table of actuator.file; "
                               "pneumatic: one linearized pneumatic actuator per truck "
                               "(sections 4.3-4.5, keys actuator.kind .. gas.*)"));
  s->Add(ParameterSpec::Path("actuator.file",
                             "measured actuator frequency response CSV (actuator.dynamics = "
                             "measured): header frequency_hz, magnitude, phase_deg"));
  s->Add(ParameterSpec::Real("actuator.bandwidth_hz", "Hz", 5.0, "omega_b/2pi",
                             "lag1 break frequency / lag2 natural frequency")
             .Positive());
  s->Add(ParameterSpec::Real("actuator.damping_ratio", "", 0.707, "xi", "lag2 damping ratio")
             .Positive());
  s->Add(ParameterSpec::Flag("actuator.lag_acceleration_feedback", true,
                             "true: the lag acts on the whole command (causal). false: printed "
                             "eq 3.4.5, acceleration feedback without lag (diagnostic only)"));
}

// The solver.* keys: the frequency grid, the critical-speed search and the
// pneumatic actuator's equivalent linearization.
void AddSolverSchema(ParameterSchema* s) {
  s->Add(
      ParameterSpec::Real("solver.f_min_hz", "Hz", 0.001, "", "lowest grid frequency").Positive());
  s->Add(
      ParameterSpec::Real("solver.f_max_hz", "Hz", 200.0, "", "highest grid frequency").Positive());
  s->Add(ParameterSpec::Real("solver.points_per_decade", "", 40.0, "",
                             "log-grid density (convergence: docs/vehicle.md)")
             .Range(2.0, 10000.0));
  s->Add(ParameterSpec::Flag("solver.compute_critical_speed", true,
                             "search the critical speed (by continuation, ~0.3-0.5 ms); false: "
                             "critical_speed_mph is absent (not computed)"));
  // The search scans up from 10 mph (CriticalSpeedOptions::v_min_mph): an end
  // at or below it leaves nothing to search.
  s->Add(ParameterSpec::Real("solver.critical_v_max_mph", "mph", 1000.0, "",
                             "upper end of the critical-speed search (from 10 mph)")
             .OpenAbove(10.0));
  s->Add(ParameterSpec::Real("solver.critical_growth", "", 1.25, "",
                             "bracketing factor of the critical-speed scan (> 1)")
             .OpenAbove(1.0));
  s->Add(ParameterSpec::Real("solver.critical_tolerance_mph", "mph", 0.05, "",
                             "bisection tolerance of the critical speed")
             .Positive());
  s->Add(ParameterSpec::Flag("solver.equivalent_linearization", true,
                             "pneumatic: the valve saturation as its equivalent (statistical) "
                             "gain at the predicted rms command; false: small signal"));
  s->Add(ParameterSpec::Flag("solver.statistical_pressures", true,
                             "pneumatic: the orifice flows, mean pressure and stiffness averaged "
                             "over the chambers' Gaussian pressures (docs/full-car-pneumatic.md); "
                             "false: at the small-signal operating point"));
  s->Add(ParameterSpec::Real("solver.equivalent_linearization_tolerance", "", 1e-4, "",
                             "pneumatic: convergence tolerance on the linearization's gains "
                             "(relative)")
             .Range(1e-12, 0.1));
  s->Add(ParameterSpec::Integer("solver.equivalent_linearization_max_iterations", 40, "",
                                "pneumatic: evaluations of the linearization allowed to converge")
             .Range(1, 1000));
}

// model.*: diagnostic variants of the equations of motion.
void AddModelOptionSchema(ParameterSchema* s) {
  s->Add(ParameterSpec::Flag("model.roll_rate_creep_on_states", true,
                             "roll-rate creep r0 a11/a on the wheelset states as on the input "
                             "(false: printed Appendix A; diagnostic)"));
  s->Add(ParameterSpec::Flag("model.printed_truck_hts_sign", false,
                             "printed sign of the h_ts terms in the truck lateral rows "
                             "(violates action-reaction; diagnostic)"));
  s->Add(ParameterSpec::Flag("model.conjugated_lag", false,
                             "actuator response conjugated (j w -> -j w: a phase lead of the "
                             "lag's magnitude; not causal, direct solve, the passive car's "
                             "stability verdict; lag1, lag2 or measured only; diagnostic)"));
}

}  // namespace

ParameterSchema VehicleSchema() {
  ParameterSchema s;
  AddVehicleTableSchema(&s);
  AddWheelRailSchema(&s);
  s.Add(ParameterSpec::Real("operation.speed_mph", "mph", 100.0, "v", "forward speed").Positive());
  AddTrackSchema(&s);
  AddControlSchema(&s);
  AddActuatorDynamicsSchema(&s);
  AddSolverSchema(&s);
  // The thesis actuator by default: Table 4.5.1 with the 0.14 in^2 valve of 5.2.
  pneumatic::AddLinearActuatorSchema(&s, 0.14);
  AddDesignLimitSchema(&s);
  AddModelOptionSchema(&s);
  return s;
}

}  // namespace railopt::vehicle
