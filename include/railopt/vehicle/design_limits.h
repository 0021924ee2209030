// A designer's limits on the linearized car, from the statistics of its
// Gaussian strokes (frequency domain): how often a stroke reaches the bump
// stops or the actuator's travel limit (Rice's formula), how far it goes over
// an exposure (Davenport's expected largest value), whether the cylinder's
// travel leaves room for the stops' compression, and the chambers' pressure
// margin to the supply. docs/full-car-pneumatic.md, "Designer's limits",
// gives the method and the keys.
#pragma once

#include <array>
#include <string>

#include <railopt/model/model.h>
#include <railopt/pneumatic/chamber.h>

namespace railopt::vehicle {

struct PneumaticCarSolution;

// The keys of the designer's limits, in internal units (in, lbf, s).
struct DesignLimits {
  double clearance_in = 1.5;                  // bump-stop clearance, > 0
  double stop_stiffness_lbf_per_in = 7400.0;  // per truck, >= 0 (0: no stops)
  double exposure_s = 600.0;                  // the peak stroke's exposure, > 0
  double curving_offset_in = 0.0;             // quasi-static stroke offset, >= 0
  double available_cfm_per_car = 25.0;        // free air the train supplies, > 0
  double line_volume_in3 = 10.0;              // valve-to-actuator passage, >= 0
};

// A zero-mean Gaussian stroke: its rms and that of its rate.
struct StrokeStatistics {
  double rms_in = 0.0;
  double rate_rms_in_s = 0.0;
};

// Rice's formula: the expected rate (1/s) of up-crossings of `level` by a
// zero-mean stationary Gaussian process, nu_0 exp(-level^2 / (2 rms^2)) with
// nu_0 = rate_rms / (2 pi rms) its zero up-crossing rate. 0 for rms = 0.
double RiceUpcrossingRate(const StrokeStatistics& s, double level);
// The rate (1/min) at which offset + x reaches +level or offset - x reaches
// -level from inside: up-crossings of level - offset and of level + offset.
double LimitReachRatePerMin(const StrokeStatistics& s, double level, double offset);
// Davenport's expected largest |x| over `duration_s`: rms (r + 0.5772 / r),
// r = sqrt(2 ln N), N = 2 nu_0 T peaks of either sign. The formula is
// asymptotic in N; N is taken at least e (r = sqrt 2) so that it stays defined
// for exposures shorter than a cycle.
double DavenportExpectedPeak(const StrokeStatistics& s, double duration_s);
// Its factor on the rms: r + 0.5772 / r for a zero up-crossing rate nu_0 (Hz).
double GaussianPeakFactor(double zero_upcrossing_rate_hz, double duration_s);

// bumpstop.clearance, bumpstop.stiffness, operation.exposure_min,
// operation.curving_offset_in, supply.available_cfm_per_car,
// actuator.line_volume_in3 (shared by the frequency and time-domain cars).
void AddDesignLimitSchema(ParameterSchema* schema);
DesignLimits ReadDesignLimits(const ParameterSet& parameters);
// The actuator as installed: the line volume added to the dead volume of
// each chamber (section 5.5).
void AddLineVolume(const ParameterSet& parameters, pneumatic::ActuatorGeometry* geometry);

// The stroke at which the actuator runs out of travel: where a chamber
// empties, or for a cylinder its own end stop (actuator.travel_in).
double TravelLimitIn(const pneumatic::ActuatorGeometry& geometry);

// The stroke metrics, in the declared order of kVehicleMetrics:
// bumpstop_contact_rate_per_min, travel_limit_crossing_rate_per_min,
// peak_stroke_in, peak_stroke_clearance_ratio (peak over the clearance). `travel_limit_in` is
// infinite without a pneumatic actuator, which leaves the crossing rate absent.
void AddStrokeLimitMetrics(const DesignLimits& limits, const std::array<StrokeStatistics, 2>& s,
                           double travel_limit_in, Metrics* metrics);

// A cylinder whose travel does not reach past the clearance plus the stops'
// compression under the truck's expected peak force (over the exposure):
// the reason it is infeasible, else empty.
std::string TravelShortfall(const DesignLimits& limits, const pneumatic::ActuatorGeometry& geometry,
                            const std::array<StrokeStatistics, 2>& stroke,
                            const std::array<double, 2>& rms_truck_force_lbf);

// The supply's margin over each chamber's predicted 3-sigma pressure (psi,
// the smallest of the four chambers), the free air per car and its share of
// supply.available_cfm_per_car: min_chamber_pressure_margin_psi,
// free_air_cfm_per_car, free_air_supply_fraction.
void AddSupplyLimitMetrics(const DesignLimits& limits, double supply_pressure_psia,
                           const PneumaticCarSolution& solution, double free_air_cfm_per_truck,
                           Metrics* metrics);

}  // namespace railopt::vehicle
