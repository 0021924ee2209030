// The 15-DOF car of lateral_model.h integrated in time on a synthesized track
// (track_excitation.h), with an ideal, lag or nonlinear pneumatic actuator per
// truck and the secondary bump stops of section 3.4b. The linear part (the car,
// and with a rational actuator its closed loop from BuildClosedLoop) is stepped
// exactly by its matrix exponential; the bump stops and the pneumatic actuators
// (pneumatic/truck_actuator.h) enter as inputs on the secondary lateral
// channels (ode/linear_part_rk4.h). docs/vehicle-time.md has the method.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "track_excitation.h"
#include <railopt/ode/linear_part_rk4.h>
#include <railopt/pneumatic/single_mass.h>
#include <railopt/pneumatic/statistics.h>
#include <railopt/pneumatic/truck_actuator.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

// Section 3.4b: beyond +-1.5 in of secondary stroke a stop of 88 800 lb/ft
// (per truck) acts between truck and carbody. stiffness 0 removes them.
struct BumpStops {
  double clearance_in = 1.5;                     // > 0
  double stiffness_lbf_per_in = 88800.0 / 12.0;  // >= 0
};

struct TimeDomainOptions {
  double duration_s = 60.0;  // simulated time, > warmup_s
  double dt_s = 1.0e-3;      // output sample interval, > 0
  double warmup_s = 5.0;     // transient discarded before the statistics, [0, duration)
  int substeps = 1;          // integrator steps per output sample, >= 1
  ode::LinearPartMethod integrator = ode::LinearPartMethod::kLawsonRk4;
  BumpStops bumpstops;
  // White Gaussian noise (g rms, independent per sample and channel, seeded by
  // the track's seed) added to the trace's acceleration columns only: the
  // sensor noise of a simulated ride test. The metrics are the car's motion.
  double trace_accel_noise_g = 0.0;  // >= 0
  bool IsValid(std::string* error) const;
  double step_s() const { return dt_s / substeps; }
};

// The pneumatic actuators of the front and rear truck (each with its own
// failure state).
struct PneumaticTrucks {
  std::array<pneumatic::TruckActuatorOptions, 2> truck;
};

// Statistics over t >= warmup. Forces are per actuator (half the truck's
// force, eq 3.4.17's convention), flows per truck.
struct TimeDomainCarResult {
  bool ok = true;
  std::string reason;
  bool infeasible = false;  // the design failed (stroke beyond the actuator), not the numerics
  std::array<pneumatic::RunningStats, 2> accel_g, stroke_in, actuator_force_lb;
  std::array<pneumatic::RunningStats, 2> stroke_rate_in_s;  // for Rice's contact rate
  pneumatic::RunningStats cg_accel_g;
  std::array<pneumatic::RunningStats, 2> supply_flow_lbm_s, valve_area_in2;
  std::array<double, 2> wd_rms_m_s2{};      // ISO 2631-1 Wd-weighted rms at the passenger points
  std::array<long, 2> bumpstop_contacts{};  // entries into contact
  std::array<long, 2> saturated_samples{};  // spool command beyond the valve's area
  ode::IntegrationSummary integration;
  pneumatic::Trace trace;
};

// A car ready to run on any number of track realizations (Run is const and
// may be called from several threads at once).
class TimeDomainCar {
 public:
  // The design's actuator must be ideal, lag1 or lag2 unless `pneumatic` is
  // given (then the design's linearized actuator is ignored). Throws UserError
  // for invalid options.
  TimeDomainCar(const VehicleDesign& design, std::optional<PneumaticTrucks> pneumatic,
                const TimeDomainOptions& options);
  ~TimeDomainCar();

  // The excitation a run needs: the record of the run's duration sampled at
  // half an integrator step, band-limited to the frequency model's grid end.
  TrackExcitationOptions TrackOptions(std::uint64_t seed) const;
  // With `record_trace`, every output sample, warm-up included, in result.trace.
  TimeDomainCarResult Run(const TrackExcitation& track, bool record_trace = false) const;

  const LateralMatrices& matrices() const;
  const TimeDomainOptions& options() const { return options_; }
  bool pneumatic() const { return pneumatic_.has_value(); }
  // Largest |eigenvalue| of the linear part (1/s): what an explicit step would face.
  double LinearPartSpectralRadius() const;

  // The assembled linear part and its stepper (time_domain_car.cc).
  struct Plant;

 private:
  TimeDomainOptions options_;
  std::optional<PneumaticTrucks> pneumatic_;
  std::unique_ptr<const Plant> plant_;
};

}  // namespace railopt::vehicle
