// The metrics and tables of the `vehicle` model's evaluation: the declared
// metric list, rms motions and power (eq 3.4.17), ride indices, the actuator
// figures of a non-pneumatic actuator, and the PSD and 1/3-octave tables.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>

#include "vehicle_model_internal.h"
#include <railopt/core/units.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/ride/ride.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle::internal {
namespace {

using units::kPi;
constexpr double kBumpstopRmsLimitIn = 0.5;  // 1.5 in bump-stop clearance / 3 sigma (3.4b)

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

}  // namespace

const std::shared_ptr<const Metrics::NameList>& VehicleMetricNames() {
  static const auto names =
      Metrics::MakeNameList({std::begin(kVehicleMetrics), std::end(kVehicleMetrics)});
  return names;
}

double Rms(const std::vector<double>& f, const std::vector<double>& psd) {
  return std::sqrt(std::max(0.0, MeanSquareLogTrapezoid(f, psd)));
}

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

double CriticalSpeedMph(const VehicleDesign& d, const PneumaticCarSolution& pn) {
  VehicleDesign at_gain = d;
  if (d.pneumatic) at_gain.actuator = pn.actuator;
  const CriticalSpeedResult cr = DesignCriticalSpeed(at_gain);
  return cr.found ? cr.speed_mph : d.critical.v_max_mph;
}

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

}  // namespace railopt::vehicle::internal
