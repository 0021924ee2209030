#include <railopt/vehicle/vehicle_model.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/pneumatic/linear_actuator_keys.h>
#include <railopt/pneumatic/sizing.h>
#include <railopt/ride/ride.h>
#include <railopt/signal/profile.h>
#include <railopt/vehicle/design_limits.h>
#include <railopt/vehicle/modal_response.h>

namespace railopt::vehicle {
namespace {

using units::kPi;
constexpr double kBumpstopRmsLimitIn = 0.5;  // 1.5 in bump-stop clearance / 3 sigma (3.4b)

// One Table 3.4.1 parameter: key vehicle.<symbol>, table unit, default.
struct VehicleKey {
  const char* key;
  const char* unit;
  double default_value;  // Table 3.4.1, in `unit`
  const char* symbol;
  const char* description;
  double VehicleParameters::*field;
  bool positive;  // > 0 (else >= 0)
};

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

// Metric and table helpers.
double Rms(const std::vector<double>& f, const std::vector<double>& psd) {
  return std::sqrt(std::max(0.0, MeanSquareLogTrapezoid(f, psd)));
}

ride::Spectrum ToSpectrum(const std::vector<double>& f, const std::vector<double>& psd,
                          double scale) {
  ride::Spectrum s;
  s.frequency_hz = f;
  s.psd.resize(psd.size());
  for (size_t i = 0; i < psd.size(); ++i) s.psd[i] = psd[i] * scale;
  return s;
}

const char* const kVehicleMetrics[] = {
    "rms_front_accel_g",
    "rms_rear_accel_g",
    "rms_cg_accel_g",
    "rms_yaw_accel_rad_s2",
    "rms_roll_accel_rad_s2",
    "rms_front_stroke_in",
    "rms_rear_stroke_in",
    "stroke_bumpstop_ratio",
    "rms_front_actuator_force_lb",
    "rms_rear_actuator_force_lb",
    "rms_front_actuator_velocity_ft_s",
    "rms_rear_actuator_velocity_ft_s",
    "avg_power_kw",
    "spectral_abscissa_1_s",
    "critical_speed_mph",
    "iso1974_front_band_ratio_1h_reduced_comfort",
    "iso1974_rear_band_ratio_1h_reduced_comfort",
    "iso1974_front_band_ratio_2_5h_reduced_comfort",
    "iso2631_wd_rms_front_m_s2",
    "iso2631_wd_rms_rear_m_s2",
    "en12299_nmv_lateral_front",
    "en12299_nmv_lateral_rear",
    "sperling_wz_lateral_front",
    "sperling_wz_lateral_rear",
    // A designer's limits on the strokes (design_limits.h).
    "bumpstop_contact_rate_per_min",
    "travel_limit_crossing_rate_per_min",
    "peak_stroke_in",
    "peak_stroke_clearance_ratio",
    // Actuator figures (pneumatic: the linearized actuator; ideal and lag
    // actuators report no flow).
    "actuator_bandwidth_hz",
    "actuator_stroke_damping_lb_s_ft",
    "actuator_loop_damping_ratio",
    "rms_valve_area_in2",
    "rms_front_valve_area_in2",
    "rms_rear_valve_area_in2",
    "valve_saturation_fraction",
    "valve_equivalent_gain",
    "equivalent_linearization_iterations",
    "avg_flow_lbm_s",
    "free_air_cfm",
    "compressor_power_hp",
    "power_isothermal_hp_per_car",
    "power_adiabatic_hp_per_car",
    "chamber_mean_pressure_psia",
    "rms_chamber_pressure_difference_psi",
    "actuator_gain_margin_db",
    "actuator_phase_margin_deg",
    "chamber_capacity_error_ratio",
    "linearization_validity",
    "min_chamber_pressure_margin_psi",
    "free_air_cfm_per_car",
    "free_air_supply_fraction",
};

// The declared metric list, shared by every evaluation's Metrics (they report
// it in this order).
const std::shared_ptr<const Metrics::NameList>& VehicleMetricNames() {
  static const auto names =
      Metrics::MakeNameList({std::begin(kVehicleMetrics), std::end(kVehicleMetrics)});
  return names;
}

// Largest ratio of a 1/3-octave band rms (1..80 Hz, the 1974 standard's range)
// to the ISO 2631 1974 horizontal reduced-comfort boundary for `hours`.
double IsoBandRatio(const ride::Spectrum& accel_in_s2, double hours) {
  double worst = 0.0;
  for (const ride::BandRms& band : ride::ThirdOctaveRms(accel_in_s2, 1.0, 80.0)) {
    const double limit = ride::Iso2631_1974HorizontalLimit(band.center_hz, hours,
                                                           ride::Iso1974Boundary::kReducedComfort);
    if (std::isfinite(limit) && limit > 0.0) worst = std::max(worst, band.rms / limit);
  }
  return worst;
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
                             "search the critical speed (~18 eigenvalue solves, ~1 ms); false: "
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

void AddCommonSchema(ParameterSchema* s) {
  for (const VehicleKey& k : kVehicleKeys) {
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
  s->Add(ParameterSpec::Real("operation.speed_mph", "mph", 100.0, "v", "forward speed").Positive());
  s->Add(ParameterSpec::Choice("track.kind", {"fra", "measured"}, "fra",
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
  s->Add(ParameterSpec::Choice("control.law", {"passive", "local"}, "passive",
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
  s->Add(ParameterSpec::Choice("actuator.dynamics",
                               {"ideal", "lag1", "lag2", "measured", "pneumatic"}, "ideal",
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
  AddSolverSchema(s);
  // The thesis actuator by default: Table 4.5.1 with the 0.14 in^2 valve of 5.2.
  pneumatic::AddLinearActuatorSchema(s, 0.14);
  AddDesignLimitSchema(s);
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

// The file a path key names, or a UserError at the key that selected it.
const std::string& RequiredPath(const ParameterSet& ps, const std::string& path_key,
                                const std::string& selector_key) {
  const std::string& path = ps.Path(path_key);
  if (path.empty())
    throw UserError(ps.Source(selector_key), selector_key,
                    "'" + ps.Choice(selector_key) + "' needs " + path_key + " (a CSV file)");
  return path;
}

// The actuator figures of an ideal, lag or measured actuator: a lag's -3 dB
// bandwidth (absent for the ideal and measured ones) and no valve, flow or power.
void AddActuatorMetrics(const Actuator& actuator, Metrics* mt) {
  const bool lag = actuator.kind == Actuator::Kind::kLag1 || actuator.kind == Actuator::Kind::kLag2;
  if (lag) {
    mt->Add("actuator_bandwidth_hz", pneumatic::MinusThreeDecibelHz([&](double f) {
              return std::abs(actuator.Response(2.0 * kPi * f));
            }));
  } else {
    mt->AddAbsent("actuator_bandwidth_hz");
  }
  // The rest of the actuator figures, in their declared order, are absent.
  const auto first = std::find(std::begin(kVehicleMetrics), std::end(kVehicleMetrics),
                               std::string_view("actuator_bandwidth_hz"));
  for (auto name = first + 1; name != std::end(kVehicleMetrics); ++name) mt->AddAbsent(*name);
}

// The effective conicity of wheelrail.profile_file (eq 2.3.1) over
// +-wheelrail.amplitude, with an intercept, as the profile study fits it.
// It replaces vehicle.conicity (which the Table 3.4.1 include sets). Throws
// UserError naming the file (bad data, too few points) or the key (a conicity
// that is not positive).
double ProfileConicity(const ParameterSet& ps) {
  const std::string& path = ps.Path("wheelrail.profile_file");
  signal::TreadRange range;
  range.lower_in = -ps.Internal("wheelrail.amplitude");
  range.upper_in = ps.Internal("wheelrail.amplitude");
  const double conicity = signal::EffectiveConicity(signal::ReadProfileCsv(path), range).value;
  if (!(conicity > 0.0))
    throw UserError(
        ps.Source("wheelrail.profile_file"), "wheelrail.profile_file",
        "effective conicity " + std::to_string(conicity) + " of " + path + " is not positive");
  return conicity;
}

// The linearized actuator as installed: its line volume in the dead volume.
pneumatic::LinearActuatorOptions InstalledLinearActuator(const ParameterSet& ps) {
  pneumatic::LinearActuatorOptions options = pneumatic::ReadLinearActuator(ps);
  AddLineVolume(ps, &options.geometry);
  return options;
}

}  // namespace

track::TrackInput VehicleDesign::MakeTrack() const {
  track::TrackInput track = measured_track.empty()
                                ? track::TrackInput(track::FraClass(track_class), track_scale)
                                : track::TrackInput(measured_track.front(), track_scale);
  track.SetMinWavelength(track_min_wavelength_in);
  return track;
}

SisoStateSpace VehicleDesign::CommandFilter() const {
  return local_control ? RealizeSensorChain(sensor) : SisoStateSpace{};
}

ControlGains VehicleDesign::Gains(const LateralMatrices& m) const {
  return local_control ? LocalController(m, cv, ca) : ControlGains{};
}

double VehicleDesign::SensorNoiseBandHz() const {
  return sensor.filter_hz > 0.0 ? sensor.filter_hz : grid.f_max_hz;
}

double VehicleDesign::CommandNoisePsd() const {
  if (!local_control || !(accel_noise_in_s2 > 0.0)) return 0.0;
  return ca * ca * accel_noise_in_s2 * accel_noise_in_s2 / SensorNoiseBandHz();
}

ParameterSchema VehicleSchema() {
  ParameterSchema s;
  AddCommonSchema(&s);
  return s;
}

VehicleDesign DesignFromParameters(const ParameterSet& ps, PneumaticForm form) {
  VehicleDesign d;
  for (const VehicleKey& k : kVehicleKeys) d.vehicle.*(k.field) = ps.Internal(k.key);
  if (!ps.Path("wheelrail.profile_file").empty()) d.vehicle.conicity = ProfileConicity(ps);
  d.speed_in_per_s = ps.Internal("operation.speed_mph");
  d.limits = ReadDesignLimits(ps);
  d.track_class = static_cast<int>(ps.Integer("track.class"));
  d.track_scale = ps.Real("track.scale");
  d.track_min_wavelength_in = ps.Internal("track.min_wavelength_ft");
  d.local_control = ps.Choice("control.law") == "local";
  d.cv = ps.Internal("control.cv");
  d.sensor.filter_hz = ps.Real("sensor.filter_hz");
  d.sensor.filter_order = static_cast<int>(ps.Integer("sensor.filter_order"));
  d.sensor.sample_hz = ps.Real("control.sample_hz");
  d.sensor.delay_s = ps.Internal("control.delay_ms");
  d.accel_noise_in_s2 = ps.Real("sensor.accel_noise_g") * units::kStandardGravity;
  d.ca = ps.Internal("control.ca");
  if (ps.Choice("track.kind") == "measured")
    d.measured_track.push_back(
        track::TabulatedSpatialPsd::FromCsv(RequiredPath(ps, "track.file", "track.kind")));
  const std::string& dyn = ps.Choice("actuator.dynamics");
  if (dyn == "measured")
    d.actuator = Actuator::FromCsv(RequiredPath(ps, "actuator.file", "actuator.dynamics"));
  d.actuator.kind = dyn == "lag1"       ? Actuator::Kind::kLag1
                    : dyn == "lag2"     ? Actuator::Kind::kLag2
                    : dyn == "measured" ? Actuator::Kind::kMeasured
                                        : Actuator::Kind::kIdeal;
  if (dyn == "pneumatic" && form == PneumaticForm::kLinearized) {
    const pneumatic::LinearActuatorOptions options = InstalledLinearActuator(ps);
    std::string why;
    if (!options.IsValid(&why))
      throw UserError(ps.Source("actuator.dynamics"), "actuator.dynamics", why);
    d.pneumatic.emplace(options);
    d.actuator = VehicleActuatorOf(*d.pneumatic, 1.0, d.CommandFilter());
    d.pneumatic_linearization.equivalent = ps.Flag("solver.equivalent_linearization");
    d.pneumatic_linearization.statistical_pressures = ps.Flag("solver.statistical_pressures");
    d.pneumatic_linearization.tolerance = ps.Real("solver.equivalent_linearization_tolerance");
    d.pneumatic_linearization.max_iterations =
        static_cast<int>(ps.Integer("solver.equivalent_linearization_max_iterations"));
  }
  d.actuator.bandwidth_hz = ps.Real("actuator.bandwidth_hz");
  d.actuator.damping_ratio = ps.Real("actuator.damping_ratio");
  d.actuator.lag_acceleration_feedback = ps.Flag("actuator.lag_acceleration_feedback");
  d.grid.f_min_hz = ps.Real("solver.f_min_hz");
  d.grid.f_max_hz = ps.Real("solver.f_max_hz");
  d.grid.points_per_decade = ps.Real("solver.points_per_decade");
  d.compute_critical_speed = ps.Flag("solver.compute_critical_speed");
  d.critical.v_max_mph = ps.Real("solver.critical_v_max_mph");
  d.critical.growth = ps.Real("solver.critical_growth");
  d.critical.tolerance_mph = ps.Real("solver.critical_tolerance_mph");
  d.model.roll_rate_creep_on_states = ps.Flag("model.roll_rate_creep_on_states");
  d.model.printed_truck_hts_sign = ps.Flag("model.printed_truck_hts_sign");
  d.actuator.conjugated = ps.Flag("model.conjugated_lag");
  if (!d.actuator.stroke_coupled()) d.actuator.command_filter = d.CommandFilter();
  return d;
}

void ValidateVehicleParameters(const ParameterSet& ps, PneumaticForm form) {
  // Measured inputs: the file must be named and must parse (UserError naming
  // the file, line and column otherwise).
  if (ps.Choice("track.kind") == "measured")
    (void)track::TabulatedSpatialPsd::FromCsv(RequiredPath(ps, "track.file", "track.kind"));
  if (ps.Choice("actuator.dynamics") == "measured")
    (void)Actuator::FromCsv(RequiredPath(ps, "actuator.file", "actuator.dynamics"));
  if (!ps.Path("wheelrail.profile_file").empty()) (void)ProfileConicity(ps);
  if (ps.Choice("actuator.dynamics") == "pneumatic" && form == PneumaticForm::kNonlinear)
    pneumatic::ValidateTruckActuator(ps);
  if (ps.Choice("actuator.dynamics") == "pneumatic" && form == PneumaticForm::kLinearized) {
    pneumatic::ValidateLinearActuator(ps);
    std::string why;
    if (!InstalledLinearActuator(ps).IsValid(&why))
      throw UserError(ps.Source("actuator.dynamics"), "actuator.dynamics", why);
  }
  if (ps.Flag("model.conjugated_lag")) {
    const std::string& dyn = ps.Choice("actuator.dynamics");
    if (dyn != "lag1" && dyn != "lag2" && dyn != "measured")
      throw UserError(
          ps.Source("model.conjugated_lag"), "model.conjugated_lag",
          "conjugates a lag: needs actuator.dynamics lag1, lag2 or measured, not '" + dyn + "'");
  }
  if (!(ps.Real("solver.f_max_hz") > ps.Real("solver.f_min_hz"))) {
    throw UserError(ps.Source("solver.f_max_hz"), "solver.f_max_hz",
                    "must be greater than solver.f_min_hz (" +
                        std::to_string(ps.Real("solver.f_min_hz")) + " Hz)");
  }
  if (!(ps.Real("solver.critical_v_max_mph") > 10.0)) {
    throw UserError(ps.Source("solver.critical_v_max_mph"), "solver.critical_v_max_mph",
                    "must exceed the 10 mph start of the search");
  }
}

double DesignSpectralAbscissa(const VehicleDesign& d) {
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  if (!d.actuator.rational()) return SpectralAbscissa(StateMatrix(m, ControlGains{}, Actuator{}));
  return SpectralAbscissa(StateMatrix(m, d.Gains(m), d.actuator));
}

CriticalSpeedResult DesignCriticalSpeed(const VehicleDesign& d) {
  // A pneumatic actuator is there (its passive impedance) whatever the law.
  const bool closed = (d.local_control && d.actuator.rational()) || d.actuator.stroke_coupled();
  const bool gains = closed && d.local_control;
  return CriticalSpeed(d.vehicle, d.model, gains ? d.cv : 0.0, gains ? d.ca : 0.0,
                       closed ? d.actuator : Actuator{}, d.critical);
}

VehicleSpectra ComputeVehicleSpectra(const VehicleDesign& d, const std::vector<double>& f_hz,
                                     double* spectral_abscissa) {
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const ControlGains gains = d.Gains(m);
  const track::TrackInput track = d.MakeTrack();
  OutputPsds psd;
  // Rational actuator (or passive car): one eigendecomposition of the closed
  // loop gives both the stability verdict and the modal frequency response.
  // A tabulated actuator has no state-space form: the passive car's abscissa
  // and the direct solve, as before.
  const bool rational = d.actuator.rational() || gains.IsZero();
  double abscissa = 0.0;
  bool done = false;
  if (rational) {
    const ModalResponse modal(
        m, BuildClosedLoop(m, gains, d.actuator.rational() ? d.actuator : Actuator{}));
    abscissa = modal.spectral_abscissa();
    // EigenSolver did not converge: the eigenvalue-only solver decides.
    if (!std::isfinite(abscissa)) abscissa = DesignSpectralAbscissa(d);
    if (modal.ok() && abscissa < 0.0) {
      modal.Compute(track, f_hz, &psd, d.CommandNoisePsd());
      psd.modal = true;
      done = true;
    }
  } else {
    abscissa = DesignSpectralAbscissa(d);
  }
  if (spectral_abscissa) *spectral_abscissa = abscissa;
  if (!(abscissa < 0.0)) return UnstableSpectra(d, abscissa);
  if (!done)
    ComputeOutputPsds(m, gains, d.actuator, track, f_hz, &psd, ResponseMethod::kDirect,
                      d.CommandNoisePsd());
  return SpectraFromOutputPsds(std::move(psd), f_hz);
}

VehicleSpectra UnstableSpectra(const VehicleDesign& d, double abscissa) {
  VehicleSpectra out;
  std::ostringstream why;
  if (!std::isfinite(abscissa)) {
    // Neither eigensolver gave finite eigenvalues (FastSpectralAbscissa's
    // infinity): no verdict on stability, a matrix out of floating-point scale.
    out.status = EvaluationStatus::kNonFinite;
    why << "the " << (d.local_control ? "closed-loop" : "passive")
        << " vehicle's eigenvalues could not be computed (state matrix out of floating-point "
           "scale or the eigensolver did not converge)";
    out.reason = why.str();
    return out;
  }
  out.status = EvaluationStatus::kUnstable;
  why << "the " << (d.local_control ? "closed-loop" : "passive") << " vehicle is unstable at "
      << d.speed_in_per_s / units::kInPerSecPerMph << " mph (largest eigenvalue real part "
      << abscissa << " 1/s)";
  out.reason = why.str();
  return out;
}

VehicleSpectra SpectraFromOutputPsds(OutputPsds&& psd, const std::vector<double>& f_hz) {
  VehicleSpectra out;
  if (!psd.finite) {
    out.status = EvaluationStatus::kNonFinite;
    out.reason = "non-finite transfer function on the frequency grid";
    return out;
  }
  const double g2 = units::kStandardGravity * units::kStandardGravity;
  // psd is not read again: its vectors move into `out` (no copies).
  auto scaled = [&](Output o, double s) {
    std::vector<double> v = std::move(psd.psd[o]);
    for (double& x : v) x *= s;
    return v;
  };
  out.frequency_hz = f_hz;
  out.front_accel_g = scaled(kFrontAccel, 1.0 / g2);
  out.rear_accel_g = scaled(kRearAccel, 1.0 / g2);
  out.cg_accel_g = scaled(kCgAccel, 1.0 / g2);
  out.yaw_accel_rad_s2 = std::move(psd.psd[kYawAccel]);
  out.roll_accel_rad_s2 = std::move(psd.psd[kRollAccel]);
  out.front_stroke_in = std::move(psd.psd[kFrontStroke]);
  out.rear_stroke_in = std::move(psd.psd[kRearStroke]);
  out.front_actuator_force_lb = scaled(kFrontForce, 0.25);  // two actuators per truck
  out.rear_actuator_force_lb = scaled(kRearForce, 0.25);
  out.front_actuator_velocity_ft_s = scaled(kFrontStrokeRate, 1.0 / 144.0);
  out.rear_actuator_velocity_ft_s = scaled(kRearStrokeRate, 1.0 / 144.0);
  for (size_t e = 0; e < out.valve_in2.size(); ++e) out.valve_in2[e] = std::move(psd.valve_psd[e]);
  return out;
}

// ----------------------------------------------------------------- vehicle

std::string_view VehicleModel::description() const {
  return "15-DOF lateral rail vehicle on random track in the frequency domain (thesis ch. 3, "
         "App. A/B): ride, stroke, actuator force and power, critical speed, ride indices";
}

std::vector<std::string> VehicleModel::metric_names() const { return *VehicleMetricNames(); }

Evaluation VehicleModel::Evaluate(const ParameterSet& ps, const EvaluationOptions& opt) const {
  return EvaluateDesign(DesignFromParameters(ps), opt);
}

namespace {

// rms accelerations, strokes, actuator forces and velocities, and the power
// of eq 3.4.17.
void AddMotionMetrics(const std::vector<double>& f, const VehicleSpectra& s, Metrics* metrics) {
  Metrics& mt = *metrics;
  const double rf = Rms(f, s.front_actuator_force_lb), rr = Rms(f, s.rear_actuator_force_lb);
  const double vf = Rms(f, s.front_actuator_velocity_ft_s),
               vr = Rms(f, s.rear_actuator_velocity_ft_s);
  const double sf = Rms(f, s.front_stroke_in), sr = Rms(f, s.rear_stroke_in);
  mt.Add("rms_front_accel_g", Rms(f, s.front_accel_g));
  mt.Add("rms_rear_accel_g", Rms(f, s.rear_accel_g));
  mt.Add("rms_cg_accel_g", Rms(f, s.cg_accel_g));
  mt.Add("rms_yaw_accel_rad_s2", Rms(f, s.yaw_accel_rad_s2));
  mt.Add("rms_roll_accel_rad_s2", Rms(f, s.roll_accel_rad_s2));
  mt.Add("rms_front_stroke_in", sf);
  mt.Add("rms_rear_stroke_in", sr);
  mt.Add("stroke_bumpstop_ratio", std::max(sf, sr) / kBumpstopRmsLimitIn);
  mt.Add("rms_front_actuator_force_lb", rf);
  mt.Add("rms_rear_actuator_force_lb", rr);
  mt.Add("rms_front_actuator_velocity_ft_s", vf);
  mt.Add("rms_rear_actuator_velocity_ft_s", vr);
  // eq 3.4.17 for each of the four actuators: (3 sigma_f) sqrt(2/pi) sigma_v.
  const double power_ft_lb_s = 2.0 * 3.0 * std::sqrt(2.0 / kPi) * (rf * vf + rr * vr);
  mt.Add("avg_power_kw", power_ft_lb_s * 12.0 / units::kInLbfPerSecPerKw);
}

// The critical speed, of a pneumatic car at its converged valve gain.
double CriticalSpeedMph(const VehicleDesign& d, const PneumaticCarSolution& pn) {
  VehicleDesign at_gain = d;
  if (d.pneumatic) at_gain.actuator = pn.actuator;
  const CriticalSpeedResult cr = DesignCriticalSpeed(at_gain);
  return cr.found ? cr.speed_mph : d.critical.v_max_mph;
}

// Ride indices on accelerations in in/s^2 (the ride library's unit); the two
// carbody-end spectra are returned for the tables.
void AddRideMetrics(const std::vector<double>& f, const VehicleSpectra& s, ride::Spectrum* front,
                    ride::Spectrum* rear, Metrics* metrics) {
  Metrics& mt = *metrics;
  const double g2 = units::kStandardGravity * units::kStandardGravity;
  *front = ToSpectrum(f, s.front_accel_g, g2);
  *rear = ToSpectrum(f, s.rear_accel_g, g2);
  mt.Add("iso1974_front_band_ratio_1h_reduced_comfort", IsoBandRatio(*front, 1.0));
  mt.Add("iso1974_rear_band_ratio_1h_reduced_comfort", IsoBandRatio(*rear, 1.0));
  mt.Add("iso1974_front_band_ratio_2_5h_reduced_comfort", IsoBandRatio(*front, 2.5));
  const double in_to_m = 0.0254;
  mt.Add("iso2631_wd_rms_front_m_s2", ride::WeightedRms(*front, ride::Weighting::kWd) * in_to_m);
  mt.Add("iso2631_wd_rms_rear_m_s2", ride::WeightedRms(*rear, ride::Weighting::kWd) * in_to_m);
  mt.Add("en12299_nmv_lateral_front", ride::En12299Nmv(nullptr, front, nullptr));
  mt.Add("en12299_nmv_lateral_rear", ride::En12299Nmv(nullptr, rear, nullptr));
  mt.Add("sperling_wz_lateral_front", ride::SperlingWz(*front, ride::SperlingDirection::kLateral));
  mt.Add("sperling_wz_lateral_rear", ride::SperlingWz(*rear, ride::SperlingDirection::kLateral));
}

// The output PSDs, and the 1/3-octave band rms (Figures 3.4.4, 3.4.8) with the
// ISO 1974 boundaries.
void AddSpectraTables(const std::vector<double>& f, const VehicleSpectra& s,
                      const ride::Spectrum& front, const ride::Spectrum& rear,
                      std::vector<Table>* tables) {
  Table t;
  t.name = "psd";
  t.columns = {"frequency_hz",
               "front_accel_g2_hz",
               "rear_accel_g2_hz",
               "cg_accel_g2_hz",
               "yaw_accel_rad2_s4_hz",
               "roll_accel_rad2_s4_hz",
               "front_stroke_in2_hz",
               "rear_stroke_in2_hz",
               "front_actuator_force_lb2_hz",
               "rear_actuator_force_lb2_hz",
               "front_actuator_velocity_ft2_s2_hz",
               "rear_actuator_velocity_ft2_s2_hz"};
  t.data = {f,
            s.front_accel_g,
            s.rear_accel_g,
            s.cg_accel_g,
            s.yaw_accel_rad_s2,
            s.roll_accel_rad_s2,
            s.front_stroke_in,
            s.rear_stroke_in,
            s.front_actuator_force_lb,
            s.rear_actuator_force_lb,
            s.front_actuator_velocity_ft_s,
            s.rear_actuator_velocity_ft_s};
  tables->push_back(std::move(t));
  // 1/3-octave band rms (Figures 3.4.4, 3.4.8) with the ISO 1974 boundaries.
  Table b;
  b.name = "third_octave";
  b.columns = {"center_hz",       "nominal_center_hz", "front_rms_g",    "rear_rms_g",
               "iso1974_rc_1h_g", "iso1974_rc_2_5h_g", "iso1974_rc_8h_g"};
  b.data.assign(b.columns.size(), {});
  const auto fb = ride::ThirdOctaveRms(front, 0.1, 40.0);
  const auto rb = ride::ThirdOctaveRms(rear, 0.1, 40.0);
  const double g = units::kStandardGravity;
  for (size_t i = 0; i < fb.size(); ++i) {
    const double c = fb[i].center_hz;
    b.data[0].push_back(c);
    b.data[1].push_back(ride::NominalThirdOctaveCenterHz(c));
    b.data[2].push_back(fb[i].rms / g);
    b.data[3].push_back(rb[i].rms / g);
    const auto lim = [&](double h) {
      const double l =
          ride::Iso2631_1974HorizontalLimit(c, h, ride::Iso1974Boundary::kReducedComfort);
      return std::isfinite(l) ? l / g : 0.0;  // 0 = outside the standard's 1-80 Hz
    };
    b.data[4].push_back(lim(1.0));
    b.data[5].push_back(lim(2.5));
    b.data[6].push_back(lim(8.0));
  }
  tables->push_back(std::move(b));
}

}  // namespace

Evaluation VehicleModel::EvaluateDesign(const VehicleDesign& d, const EvaluationOptions& opt) {
  std::string why;
  if (!d.vehicle.IsValid(&why) || !d.actuator.IsValid(&why) || !d.grid.IsValid(&why) ||
      !d.critical.IsValid(&why))
    return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, why);
  const std::vector<double> f = d.grid.Build();
  double abscissa = 0.0;
  VehicleSpectra s;
  PneumaticCarSolution pn;
  if (d.pneumatic) {
    if (!d.pneumatic_linearization.IsValid(&why))
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, why);
    pn = SolvePneumaticCar(d, *d.pneumatic, d.pneumatic_linearization, f, &s, &abscissa);
    if (pn.status != EvaluationStatus::kOk) return Evaluation::Failure(pn.status, pn.reason);
  } else {
    s = ComputeVehicleSpectra(d, f, &abscissa);
  }
  if (s.status != EvaluationStatus::kOk) return Evaluation::Failure(s.status, s.reason);
  const std::array<StrokeStatistics, 2> strokes = {
      StrokeStatistics{Rms(f, s.front_stroke_in), 12.0 * Rms(f, s.front_actuator_velocity_ft_s)},
      StrokeStatistics{Rms(f, s.rear_stroke_in), 12.0 * Rms(f, s.rear_actuator_velocity_ft_s)}};
  double travel_limit_in = std::numeric_limits<double>::infinity();
  if (d.pneumatic) {
    const pneumatic::ActuatorGeometry& geometry = d.pneumatic->options().geometry;
    // Two actuators' forces per truck (the force PSDs are per actuator).
    const std::string short_travel = TravelShortfall(
        d.limits, geometry, strokes,
        {2.0 * Rms(f, s.front_actuator_force_lb), 2.0 * Rms(f, s.rear_actuator_force_lb)});
    if (!short_travel.empty())
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, short_travel);
    travel_limit_in = TravelLimitIn(geometry);
  }

  Evaluation ev;
  ev.metrics = Metrics(VehicleMetricNames());  // reported in the declared order
  Metrics& mt = ev.metrics;
  AddMotionMetrics(f, s, &mt);
  mt.Add("spectral_abscissa_1_s", abscissa);
  if (d.compute_critical_speed) {
    mt.Add("critical_speed_mph", CriticalSpeedMph(d, pn));
  } else {
    mt.AddAbsent("critical_speed_mph");
  }
  ride::Spectrum front, rear;
  AddRideMetrics(f, s, &front, &rear, &mt);
  AddStrokeLimitMetrics(d.limits, strokes, travel_limit_in, &mt);
  if (d.pneumatic) {
    AddPneumaticMetrics(*d.pneumatic, pn, &mt);
    AddSupplyLimitMetrics(d.limits, d.pneumatic->options().supply.supply_pressure, pn,
                          mt.Get("free_air_cfm"), &mt);
  } else {
    AddActuatorMetrics(d.actuator, &mt);
  }
  std::string bad;
  if (!mt.AllFinite(&bad))
    return Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");

  if (opt.record_tables) AddSpectraTables(f, s, front, rear, &ev.tables);
  return ev;
}

// ------------------------------------------------------ gain gradients

namespace {

// A metric with an exact gain gradient: the rms of one output PSD times
// sqrt(psd_scale) (the unit conversion of ComputeVehicleSpectra), or the
// average power.
struct GradientMetric {
  const char* name;
  Output output;
  double psd_scale;  // metric^2 per internal unit^2
};

const GradientMetric* FindGradientMetric(const std::string& name) {
  static const double g2 = units::kStandardGravity * units::kStandardGravity;
  static const GradientMetric kMetrics[] = {
      {"rms_front_accel_g", kFrontAccel, 1.0 / g2},
      {"rms_rear_accel_g", kRearAccel, 1.0 / g2},
      {"rms_cg_accel_g", kCgAccel, 1.0 / g2},
      {"rms_yaw_accel_rad_s2", kYawAccel, 1.0},
      {"rms_roll_accel_rad_s2", kRollAccel, 1.0},
      {"rms_front_stroke_in", kFrontStroke, 1.0},
      {"rms_rear_stroke_in", kRearStroke, 1.0},
      {"rms_front_actuator_force_lb", kFrontForce, 0.25},  // two actuators per truck
      {"rms_rear_actuator_force_lb", kRearForce, 0.25},
      {"rms_front_actuator_velocity_ft_s", kFrontStrokeRate, 1.0 / 144.0},
      {"rms_rear_actuator_velocity_ft_s", kRearStrokeRate, 1.0 / 144.0},
  };
  for (const GradientMetric& m : kMetrics)
    if (name == m.name) return &m;
  return nullptr;
}

constexpr const char* kPowerMetric = "avg_power_kw";

}  // namespace

bool VehicleModel::DesignGainGradients(const VehicleDesign& d,
                                       const std::vector<std::string>& metrics,
                                       std::vector<std::array<double, 2>>* gradient,
                                       std::vector<double>* values) {
  RAILOPT_CHECK(gradient != nullptr, "gradient is required");
  for (const std::string& name : metrics)
    if (name != kPowerMetric && FindGradientMetric(name) == nullptr) return false;
  // Pneumatic: the equivalent gain depends on the gains too; no exact form
  // here. Nor with a noisy accelerometer (its command noise scales with C_a).
  if (!d.local_control || !d.actuator.rational() || d.pneumatic || d.CommandNoisePsd() > 0.0)
    return false;
  std::string why;
  if (!d.vehicle.IsValid(&why) || !d.actuator.IsValid(&why) || !d.grid.IsValid(&why)) return false;
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  // Evaluate() fails for an unstable loop: no gradient either.
  if (!(DesignSpectralAbscissa(d) < 0.0)) return false;
  const ControlGains gains = d.Gains(m);
  // The local controller is linear in (cv, ca): dG/dcv = LocalController(1, 0).
  const std::vector<ControlGains> dgains = {LocalController(m, 1.0, 0.0),
                                            LocalController(m, 0.0, 1.0)};
  const std::vector<double> f = d.grid.Build();
  OutputPsds psd;
  std::vector<OutputPsdArray> dpsd;
  ComputeOutputPsdsWithGainDerivatives(m, gains, d.actuator, d.MakeTrack(), f, dgains, &psd, &dpsd);
  if (!psd.finite) return false;

  // rms = sqrt(scale MS), MS = the log-trapezoid of the PSD (linear in it), so
  // d rms = scale dMS / (2 rms) on the same grid and rule as the metric.
  auto rms_and_gradient = [&](const GradientMetric& gm, std::array<double, 2>* dr) {
    const double ms = gm.psd_scale * MeanSquareLogTrapezoid(f, psd.psd[gm.output]);
    const double r = std::sqrt(std::max(0.0, ms));
    for (size_t j = 0; j < 2; ++j) {
      const double dms = gm.psd_scale * MeanSquareLogTrapezoid(f, dpsd[j][gm.output]);
      (*dr)[j] = r > 0.0 ? 0.5 * dms / r : std::numeric_limits<double>::quiet_NaN();
    }
    return r;
  };
  gradient->assign(metrics.size(), {0.0, 0.0});
  if (values) values->assign(metrics.size(), 0.0);
  for (size_t i = 0; i < metrics.size(); ++i) {
    std::array<double, 2>& out = (*gradient)[i];
    double value = 0.0;
    if (metrics[i] == kPowerMetric) {
      // eq 3.4.17 as in EvaluateDesign: P = c (rf vf + rr vr), product rule.
      const double c = 2.0 * 3.0 * std::sqrt(2.0 / kPi) * 12.0 / units::kInLbfPerSecPerKw;
      std::array<double, 2> drf, dvf, drr, dvr;
      const double rf = rms_and_gradient(*FindGradientMetric("rms_front_actuator_force_lb"), &drf);
      const double vf =
          rms_and_gradient(*FindGradientMetric("rms_front_actuator_velocity_ft_s"), &dvf);
      const double rr = rms_and_gradient(*FindGradientMetric("rms_rear_actuator_force_lb"), &drr);
      const double vr =
          rms_and_gradient(*FindGradientMetric("rms_rear_actuator_velocity_ft_s"), &dvr);
      value = c * (rf * vf + rr * vr);
      for (size_t j = 0; j < 2; ++j)
        out[j] = c * (drf[j] * vf + rf * dvf[j] + drr[j] * vr + rr * dvr[j]);
    } else {
      value = rms_and_gradient(*FindGradientMetric(metrics[i]), &out);
    }
    // A zero rms has no derivative (sqrt at 0); non-finite: no answer.
    if (!std::isfinite(value) || !std::isfinite(out[0]) || !std::isfinite(out[1])) return false;
    if (values) (*values)[i] = value;
  }
  return true;
}

bool VehicleModel::HasMetricGradients(const std::vector<std::string>& keys) const {
  if (keys.empty()) return false;
  for (const std::string& k : keys)
    if (k != "control.cv" && k != "control.ca") return false;
  return true;
}

bool VehicleModel::MetricGradients(const ParameterSet& ps, const std::vector<std::string>& keys,
                                   const std::vector<std::string>& metrics,
                                   std::vector<std::vector<double>>* jacobian) const {
  if (!HasMetricGradients(keys) || jacobian == nullptr) return false;
  VehicleDesign d;
  try {
    d = DesignFromParameters(ps);
  } catch (const UserError&) {
    return false;  // Evaluate() would report it; the caller falls back.
  }
  std::vector<std::array<double, 2>> g;
  if (!DesignGainGradients(d, metrics, &g)) return false;
  // Chain rule to the keys' units: cv_internal = cv_key * (the key's internal factor).
  const double dcv = ps.schema().Find("control.cv")->internal_factor;
  const double dca = ps.schema().Find("control.ca")->internal_factor;
  jacobian->assign(metrics.size(), std::vector<double>(keys.size(), 0.0));
  for (size_t i = 0; i < metrics.size(); ++i)
    for (size_t j = 0; j < keys.size(); ++j)
      (*jacobian)[i][j] = keys[j] == "control.cv" ? g[i][0] * dcv : g[i][1] * dca;
  return true;
}

// ----------------------------------------------------------------- modes

ModesModel::ModesModel()
    : VehicleSchemaModel([] {
        ParameterSchema s = VehicleSchema();
        s.Add(ParameterSpec::Real("modes.f_max_hz", "Hz", 10.0, "",
                                  "list modes with natural frequency below this (Figure 2.4.2)")
                  .Positive());
        return s;
      }()) {}

std::string_view ModesModel::description() const {
  // Table and metrics hold numbers only: the dominant-DOF index is named here.
  static const std::string text = [] {
    std::string t =
        "modal frequencies, damping ratios and dominant DOF below 10 Hz, and critical speed, "
        "of the 15-DOF lateral vehicle (thesis 2.4, Figure 2.4.2). dominant_dof_index:";
    for (int k = 0; k < kDof; ++k)
      t += std::string(k == 0 ? " " : ", ") + std::to_string(k) + " " + DofDescription(k);
    return t;
  }();
  return text;
}

namespace {

bool CarbodyDof(int dof) { return dof == kYc || dof == kPsiC || dof == kPhiC; }

// The lowest listed mode whose dominant DOF satisfies `pick`: its natural
// frequency and damping ratio, absent when there is none.
template <typename Pick>
void AddFirstModeOf(const std::vector<Mode>& modes, Pick pick, const std::string& prefix,
                    Evaluation* ev) {
  const Mode* found = nullptr;
  for (const Mode& m : modes) {
    if (pick(m.dominant_dof)) {
      found = &m;
      break;
    }
  }
  if (found == nullptr) {
    ev->metrics.AddAbsent(prefix + "_frequency_hz");
    ev->metrics.AddAbsent(prefix + "_damping_ratio");
    return;
  }
  ev->metrics.Add(prefix + "_frequency_hz", found->natural_frequency_hz);
  ev->metrics.Add(prefix + "_damping_ratio", found->damping_ratio);
}

}  // namespace

std::vector<std::string> ModesModel::metric_names() const {
  std::vector<std::string> names = {"critical_speed_mph",
                                    "spectral_abscissa_1_s",
                                    "num_modes",
                                    "kinematic_frequency_hz",
                                    "kinematic_damping_ratio",
                                    "secondary_lateral_frequency_hz",
                                    "secondary_lateral_damping_ratio"};
  for (int i = 1; i <= kMaxModes; ++i) {
    names.push_back("mode_" + std::to_string(i) + "_frequency_hz");
    names.push_back("mode_" + std::to_string(i) + "_damping_ratio");
    names.push_back("mode_" + std::to_string(i) + "_dominant_dof");
  }
  return names;
}

Evaluation ModesModel::Evaluate(const ParameterSet& ps, const EvaluationOptions&) const {
  VehicleDesign d = DesignFromParameters(ps);
  const double f_max = ps.Real("modes.f_max_hz");
  const LateralMatrices m = AssembleLateral(d.vehicle, d.speed_in_per_s, d.model);
  const ControlGains g = d.actuator.rational() ? d.Gains(m) : ControlGains{};
  const std::optional<std::vector<Mode>> found =
      OscillatoryModes(m, g, d.actuator.rational() ? d.actuator : Actuator{}, f_max);
  if (!found) {
    return Evaluation::Failure(EvaluationStatus::kNonFinite,
                               "the eigenvalues of the state matrix could not be computed");
  }
  const std::vector<Mode>& modes = *found;
  Evaluation ev;
  if (d.compute_critical_speed) {
    const CriticalSpeedResult cr = DesignCriticalSpeed(d);
    ev.metrics.Add("critical_speed_mph", cr.found ? cr.speed_mph : d.critical.v_max_mph);
  } else {
    ev.metrics.AddAbsent("critical_speed_mph");
  }
  ev.metrics.Add("spectral_abscissa_1_s", DesignSpectralAbscissa(d));
  ev.metrics.Add("num_modes", static_cast<double>(modes.size()));
  // Figure 2.4.2's two families: kinematic (truck/wheelset-dominated) modes
  // and the secondary suspension's carbody-lateral mode.
  AddFirstModeOf(
      modes, [](int dof) { return !CarbodyDof(dof); }, "kinematic", &ev);
  AddFirstModeOf(
      modes, [](int dof) { return dof == kYc; }, "secondary_lateral", &ev);
  Table t;
  t.name = "modes";
  t.columns = {"mode",          "natural_frequency_hz", "damped_frequency_hz",
               "damping_ratio", "dominant_dof_index",   "dominant_energy_share"};
  t.data.assign(t.columns.size(), {});
  for (int i = 0; i < kMaxModes; ++i) {
    const std::string p = "mode_" + std::to_string(i + 1);
    if (i >= static_cast<int>(modes.size())) {  // num_modes says how many are real
      for (const char* figure : {"_frequency_hz", "_damping_ratio", "_dominant_dof"})
        ev.metrics.AddAbsent(p + figure);
      continue;
    }
    const Mode& mode = modes[static_cast<size_t>(i)];
    ev.metrics.Add(p + "_frequency_hz", mode.natural_frequency_hz);
    ev.metrics.Add(p + "_damping_ratio", mode.damping_ratio);
    ev.metrics.Add(p + "_dominant_dof", static_cast<double>(mode.dominant_dof));
  }
  for (size_t i = 0; i < modes.size(); ++i) {
    t.data[0].push_back(static_cast<double>(i + 1));
    t.data[1].push_back(modes[i].natural_frequency_hz);
    t.data[2].push_back(modes[i].damped_frequency_hz);
    t.data[3].push_back(modes[i].damping_ratio);
    t.data[4].push_back(modes[i].dominant_dof);
    t.data[5].push_back(modes[i].dominant_share);
  }
  ev.tables.push_back(std::move(t));  // always: the modal table is this model's product
  return ev;
}

}  // namespace railopt::vehicle
