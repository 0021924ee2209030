#include <railopt/vehicle/design_limits.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <railopt/core/units.h>
#include <railopt/vehicle/pneumatic_car.h>

namespace railopt::vehicle {
namespace {

constexpr double kEulerGamma = 0.5772156649;  // Davenport's constant
constexpr double kSecondsPerMinute = 60.0;
constexpr double kPressureSigmas = 3.0;  // the predicted excursion: 3 sigma

double ZeroUpcrossingRate(const StrokeStatistics& s) {
  return s.rms_in > 0.0 ? s.rate_rms_in_s / (units::kTwoPi * s.rms_in) : 0.0;
}

// The car's rate: the sum over the two trucks.
double CarRatePerMin(const std::array<StrokeStatistics, 2>& s, double level, double offset) {
  return LimitReachRatePerMin(s[0], level, offset) + LimitReachRatePerMin(s[1], level, offset);
}

}  // namespace

double RiceUpcrossingRate(const StrokeStatistics& s, double level) {
  if (!(s.rms_in > 0.0)) return 0.0;
  if (std::isinf(level)) return 0.0;
  const double u = level / s.rms_in;
  return ZeroUpcrossingRate(s) * std::exp(-0.5 * u * u);
}

double LimitReachRatePerMin(const StrokeStatistics& s, double level, double offset) {
  return kSecondsPerMinute *
         (RiceUpcrossingRate(s, level - offset) + RiceUpcrossingRate(s, level + offset));
}

double GaussianPeakFactor(double zero_upcrossing_rate_hz, double duration_s) {
  const double peaks = std::max(2.0 * zero_upcrossing_rate_hz * duration_s, std::exp(1.0));
  const double r = std::sqrt(2.0 * std::log(peaks));
  return r + kEulerGamma / r;
}

double DavenportExpectedPeak(const StrokeStatistics& s, double duration_s) {
  return s.rms_in * GaussianPeakFactor(ZeroUpcrossingRate(s), duration_s);
}

void AddDesignLimitSchema(ParameterSchema* s) {
  using Spec = ParameterSpec;
  s->Add(Spec::Real("bumpstop.clearance", "in", 1.5, "",
                    "secondary lateral stroke at which the bump stops engage (section 3.4b)")
             .Positive());
  s->Add(Spec::Real("bumpstop.stiffness", "lb/ft", 88800.0, "",
                    "bump stop stiffness per truck (section 3.4b); 0 removes the stops")
             .NonNegative());
  s->Add(Spec::Real("operation.exposure_min", "min", 10.0, "",
                    "track time over which peak_stroke_in is the expected largest stroke")
             .Positive());
  s->Add(Spec::Real("operation.curving_offset_in", "in", 0.0, "",
                    "quasi-static secondary stroke of curving (cant deficiency), added to the "
                    "random stroke in peak_stroke_in and the crossing rates")
             .NonNegative());
  s->Add(Spec::Real("supply.available_cfm_per_car", "cfm", 25.0, "",
                    "free air the train's compressor supplies per car (section 5.5: 13-25)")
             .Positive());
  s->Add(Spec::Real("actuator.line_volume_in3", "in^3", 10.0, "",
                    "valve-to-actuator passage per chamber, added to actuator.dead_volume "
                    "(section 5.5: 10-20 in^3)")
             .NonNegative());
}

DesignLimits ReadDesignLimits(const ParameterSet& p) {
  DesignLimits d;
  d.clearance_in = p.Internal("bumpstop.clearance");
  d.stop_stiffness_lbf_per_in = p.Internal("bumpstop.stiffness");
  d.exposure_s = p.Real("operation.exposure_min") * kSecondsPerMinute;
  d.curving_offset_in = p.Internal("operation.curving_offset_in");
  d.available_cfm_per_car = p.Real("supply.available_cfm_per_car");
  d.line_volume_in3 = p.Internal("actuator.line_volume_in3");
  return d;
}

void AddLineVolume(const ParameterSet& p, pneumatic::ActuatorGeometry* geometry) {
  geometry->dead_volume += p.Internal("actuator.line_volume_in3");
}

double TravelLimitIn(const pneumatic::ActuatorGeometry& geometry) {
  const double empties = pneumatic::Actuator(geometry).StrokeLimit();
  if (geometry.kind != pneumatic::ActuatorKind::kCylinder) return empties;
  return std::min(empties, geometry.cylinder_half_stroke);
}

void AddStrokeLimitMetrics(const DesignLimits& limits, const std::array<StrokeStatistics, 2>& s,
                           double travel_limit_in, Metrics* mt) {
  const double offset = limits.curving_offset_in;
  mt->Add("bumpstop_contact_rate_per_min", CarRatePerMin(s, limits.clearance_in, offset));
  // No travel limit (an actuator other than pneumatic): no crossings to count.
  if (std::isfinite(travel_limit_in)) {
    mt->Add("travel_limit_crossing_rate_per_min", CarRatePerMin(s, travel_limit_in, offset));
  } else {
    mt->AddAbsent("travel_limit_crossing_rate_per_min");
  }
  const double peak = std::max(DavenportExpectedPeak(s[0], limits.exposure_s),
                               DavenportExpectedPeak(s[1], limits.exposure_s)) +
                      offset;
  mt->Add("peak_stroke_in", peak);
  mt->Add("peak_stroke_clearance_ratio", peak / limits.clearance_in);
}

std::string TravelShortfall(const DesignLimits& limits, const pneumatic::ActuatorGeometry& geometry,
                            const std::array<StrokeStatistics, 2>& stroke,
                            const std::array<double, 2>& rms_truck_force_lbf) {
  if (geometry.kind != pneumatic::ActuatorKind::kCylinder) return {};
  if (!(limits.stop_stiffness_lbf_per_in > 0.0)) return {};
  double compression = 0.0;
  for (int k = 0; k < 2; ++k) {
    // The force's Gaussian peak over the exposure, counted on its stroke's
    // cycles (the force rate's spectrum is not computed).
    const double peak_force = rms_truck_force_lbf[k] *
                              GaussianPeakFactor(ZeroUpcrossingRate(stroke[k]), limits.exposure_s);
    compression = std::max(compression, peak_force / limits.stop_stiffness_lbf_per_in);
  }
  const double needed = limits.clearance_in + compression;
  if (geometry.cylinder_half_stroke >= needed) return {};
  std::ostringstream why;
  why << "actuator.travel_in " << geometry.cylinder_half_stroke
      << " in is below the bump-stop clearance " << limits.clearance_in
      << " in plus the stops' compression " << compression << " in at the expected peak force";
  return why.str();
}

void AddSupplyLimitMetrics(const DesignLimits& limits, double supply_pressure_psia,
                           const PneumaticCarSolution& solution, double free_air_cfm_per_truck,
                           Metrics* mt) {
  // Each chamber of a truck swings by half the pressure difference about the
  // mean (the two chambers mirror each other in the linearization).
  double margin = std::numeric_limits<double>::infinity();
  for (const TruckLinearization& t : solution.truck) {
    const double chamber_rms = 0.5 * t.rms_pressure_difference_psi;
    margin =
        std::min(margin, supply_pressure_psia - t.gains.pressure - kPressureSigmas * chamber_rms);
  }
  mt->Add("min_chamber_pressure_margin_psi", margin);
  constexpr double kTrucksPerCar = 2.0;
  const double per_car = kTrucksPerCar * free_air_cfm_per_truck;
  mt->Add("free_air_cfm_per_car", per_car);
  mt->Add("free_air_supply_fraction", per_car / limits.available_cfm_per_car);
}

}  // namespace railopt::vehicle
