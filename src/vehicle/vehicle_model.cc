// The `vehicle` model: a VehicleDesign's spectra (the modal response of a
// stable closed loop, else the direct solve) and its evaluation into the
// declared metrics. The schema, parameter reading, validation, metrics, gain
// gradients and the `modes` model are their own files beside this one.
#include <railopt/vehicle/vehicle_model.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vehicle_model_internal.h"
#include <railopt/core/units.h>
#include <railopt/vehicle/design_limits.h>
#include <railopt/vehicle/modal_response.h>

namespace railopt::vehicle {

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

std::string_view VehicleModel::description() const {
  return "15-DOF lateral rail vehicle on random track in the frequency domain (thesis ch. 3, "
         "App. A/B): ride, stroke, actuator force and power, critical speed, ride indices";
}

std::vector<std::string> VehicleModel::metric_names() const {
  return *internal::VehicleMetricNames();
}

Evaluation VehicleModel::Evaluate(const ParameterSet& ps, const EvaluationOptions& opt) const {
  return EvaluateDesign(DesignFromParameters(ps), opt);
}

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
      StrokeStatistics{internal::Rms(f, s.front_stroke_in),
                       12.0 * internal::Rms(f, s.front_actuator_velocity_ft_s)},
      StrokeStatistics{internal::Rms(f, s.rear_stroke_in),
                       12.0 * internal::Rms(f, s.rear_actuator_velocity_ft_s)}};
  double travel_limit_in = std::numeric_limits<double>::infinity();
  if (d.pneumatic) {
    const pneumatic::ActuatorGeometry& geometry = d.pneumatic->options().geometry;
    // Two actuators' forces per truck (the force PSDs are per actuator).
    const std::string short_travel =
        TravelShortfall(d.limits, geometry, strokes,
                        {2.0 * internal::Rms(f, s.front_actuator_force_lb),
                         2.0 * internal::Rms(f, s.rear_actuator_force_lb)});
    if (!short_travel.empty())
      return Evaluation::Failure(EvaluationStatus::kInfeasibleDesign, short_travel);
    travel_limit_in = TravelLimitIn(geometry);
  }

  Evaluation ev;
  ev.metrics = Metrics(internal::VehicleMetricNames());  // reported in the declared order
  Metrics& mt = ev.metrics;
  internal::AddMotionMetrics(f, s, &mt);
  mt.Add("spectral_abscissa_1_s", abscissa);
  if (d.compute_critical_speed) {
    mt.Add("critical_speed_mph", internal::CriticalSpeedMph(d, pn));
  } else {
    mt.AddAbsent("critical_speed_mph");
  }
  ride::Spectrum front, rear;
  internal::AddRideMetrics(f, s, &front, &rear, &mt);
  AddStrokeLimitMetrics(d.limits, strokes, travel_limit_in, &mt);
  if (d.pneumatic) {
    AddPneumaticMetrics(*d.pneumatic, pn, &mt);
    AddSupplyLimitMetrics(d.limits, d.pneumatic->options().supply.supply_pressure, pn,
                          mt.Get("free_air_cfm"), &mt);
  } else {
    internal::AddActuatorMetrics(d.actuator, &mt);
  }
  std::string bad;
  if (!mt.AllFinite(&bad))
    return Evaluation::Failure(EvaluationStatus::kNonFinite, "metric " + bad + " is not finite");

  if (opt.record_tables) internal::AddSpectraTables(f, s, front, rear, &ev.tables);
  return ev;
}

}  // namespace railopt::vehicle
