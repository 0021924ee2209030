// The `vehicle` and `modes` models (railopt::Model) of the 15-DOF lateral car,
// and a direct C++ API on a design struct in internal units.
//
// `vehicle`: ride, stroke, actuator force/velocity/power, critical speed and
// ride indices of a passive or locally controlled car on random track (thesis
// chapter 3), and output spectra for identification (spectral()). `modes`: the
// modal table below 10 Hz and the critical speed (thesis 2.4, Figure 2.4.2).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <railopt/model/model.h>
#include <railopt/track/track_psd.h>
#include <railopt/vehicle/active_control.h>
#include <railopt/vehicle/design_limits.h>
#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/frequency_response.h>
#include <railopt/vehicle/lateral_model.h>
#include <railopt/vehicle/pneumatic_car.h>
#include <railopt/vehicle/sensor_chain.h>
#include <railopt/vehicle/vehicle_spectra_adapter.h>

namespace railopt::vehicle {

// Every input of one evaluation, internal units.
struct VehicleDesign {
  VehicleParameters vehicle;
  ModelOptions model;
  double speed_in_per_s = 100.0 * 17.6;  // > 0
  // Track: FRA class (analytic) unless `measured_track` is set.
  int track_class = 6;
  std::vector<track::TabulatedSpatialPsd> measured_track;  // 0 or 1 element
  double track_scale = 1.0;                                // roughness factor on both PSDs, >= 0
  double track_min_wavelength_in = 0.0;
  SensorChain sensor;  // the ride controller's anti-alias filter, hold and delay
  // The accelerometers' white noise, rms over the sensor band (in/s^2;
  // sensor.accel_noise_g), fed back through the ride controller.
  double accel_noise_in_s2 = 0.0;
  bool local_control = false;
  double cv = 9000.0 / 12.0;  // lbf-s/in (thesis 9000 lb-s/ft)
  double ca = 400.0 / 12.0;   // lbf-s^2/in (thesis 400 lb-s^2/ft)
  Actuator actuator;
  // actuator.dynamics = "pneumatic": the linearized pneumatic actuator of each
  // truck, built once with its operating point (`actuator` then holds its
  // small-signal realization), and how its valve saturation is linearized.
  std::optional<pneumatic::LinearActuator> pneumatic;
  PneumaticLinearization pneumatic_linearization;
  FrequencyGrid grid;
  bool compute_critical_speed = true;
  CriticalSpeedOptions critical;
  // The designer's limits: bump stops, exposure, curving offset, air supply.
  DesignLimits limits;

  track::TrackInput MakeTrack() const;
  // The sensor chain's rational form when the ride controller is on (its
  // states would only be carried along otherwise).
  SisoStateSpace CommandFilter() const;
  ControlGains Gains(const LateralMatrices& m) const;
  // The band the noise's rms is given over (Hz): the anti-alias filter's
  // cut-off when there is one, else the grid's end (docs/vehicle.md).
  double SensorNoiseBandHz() const;
  // The one-sided PSD (lbf^2/Hz, flat) of each truck's command noise C_a n,
  // n the accelerometer's noise of density accel_noise^2 / band: 0 without
  // the ride controller or the noise.
  double CommandNoisePsd() const;
};

// Output PSDs of a design on a caller's frequency grid (for identification):
// one-sided, unit^2/Hz, in the unit each name ends with (g, in, rad/s^2,
// lb per actuator, ft/s). status kUnstable (with reason) when the closed loop
// is unstable; then the vectors are empty.
struct VehicleSpectra {
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string reason;
  std::vector<double> frequency_hz;
  std::vector<double> front_accel_g, rear_accel_g, cg_accel_g;
  std::vector<double> yaw_accel_rad_s2, roll_accel_rad_s2;
  std::vector<double> front_stroke_in, rear_stroke_in;
  std::vector<double> front_actuator_force_lb, rear_actuator_force_lb;  // per actuator
  std::vector<double> front_actuator_velocity_ft_s, rear_actuator_velocity_ft_s;
  // Pneumatic actuators: valve command and area (in^4/Hz), ValveOutput order.
  std::array<std::vector<double>, kNumValveOutputs> valve_in2;
};
VehicleSpectra ComputeVehicleSpectra(const VehicleDesign& design, const std::vector<double>& f_hz,
                                     double* spectral_abscissa = nullptr);
// The pieces of it: the failure of an unstable design (abscissa >= 0, 1/s;
// kNonFinite when the abscissa itself is not finite), and the spectra of
// computed output PSDs (kNonFinite when they are not finite).
VehicleSpectra UnstableSpectra(const VehicleDesign& design, double abscissa);
VehicleSpectra SpectraFromOutputPsds(OutputPsds&& psd, const std::vector<double>& f_hz);

// Stability of a design at its speed: spectral abscissa (1/s) of the closed
// loop (the passive car when the actuator is tabulated, which has no
// state-space form).
double DesignSpectralAbscissa(const VehicleDesign& design);
CriticalSpeedResult DesignCriticalSpeed(const VehicleDesign& design);

// Schema shared by both models: vehicle.*, operation.*, track.*, control.*,
// actuator.*, solver.*, model.*.
ParameterSchema VehicleSchema();
// How a model carries actuator.dynamics = "pneumatic": linearized about its
// operating point (the frequency-domain car: VehicleDesign::pneumatic is set)
// or nonlinear (the time-domain car reads pneumatic::ReadTruckActuator itself;
// the design's actuator is then left ideal).
enum class PneumaticForm { kLinearized, kNonlinear };
// Reads a ParameterSet of VehicleSchema() (converting to internal units).
VehicleDesign DesignFromParameters(const ParameterSet& parameters,
                                   PneumaticForm form = PneumaticForm::kLinearized);
// The cross-key checks of a ParameterSet of VehicleSchema() (measured files
// named and readable, the pneumatic actuator, the solver's ranges); throws
// UserError naming the key.
void ValidateVehicleParameters(const ParameterSet& parameters,
                               PneumaticForm form = PneumaticForm::kLinearized);

// What both models of the car share: a schema of VehicleSchema()'s keys (and
// the model's own), constant thread safety, its checks and Clone.
template <class Derived>
class VehicleSchemaModel : public Model {
 public:
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  void Validate(const ParameterSet& parameters) const override {
    ValidateVehicleParameters(parameters);
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<Derived>(); }

 protected:
  explicit VehicleSchemaModel(ParameterSchema schema = VehicleSchema())
      : schema_(std::move(schema)) {}

 private:
  ParameterSchema schema_;
};

class VehicleModel final : public VehicleSchemaModel<VehicleModel> {
 public:
  std::string_view name() const override { return "vehicle"; }
  std::string_view description() const override;
  std::vector<std::string> metric_names() const override;
  // The critical speed with solver.compute_critical_speed, the bandwidth of a
  // lag or pneumatic actuator, the valve, air and chamber figures of a
  // pneumatic one (vehicle/metric_requirements.cc).
  bool ComputesMetric(const ParameterSet& parameters, std::string_view metric,
                      MetricRequirement* needed) const override;
  Evaluation Evaluate(const ParameterSet& parameters,
                      const EvaluationOptions& options) const override;

  // Exact derivatives for keys control.cv (lb-s/ft) and control.ca (lb-s^2/ft)
  // of the metrics kGradientMetrics below; true for any non-empty subset of
  // those two keys. MetricGradients() returns false for another key or metric,
  // for a passive car or a measured actuator, and when the evaluation would
  // fail (invalid, unstable, non-finite).
  bool MetricGradients(const ParameterSet& parameters, const std::vector<std::string>& keys,
                       const std::vector<std::string>& metrics,
                       std::vector<std::vector<double>>* jacobian) const override;
  bool HasMetricGradients(const std::vector<std::string>& keys) const override;

  // The output PSDs of ComputeVehicleSpectra (vehicle/vehicle_spectra_adapter.h).
  const SpectralModel* spectral() const override { return &spectra_; }

  // The same evaluation on a design struct.
  static Evaluation EvaluateDesign(const VehicleDesign& design, const EvaluationOptions& options);
  // d metric / d cv (per lbf-s/in) and d metric / d ca (per lbf-s^2/in) of a
  // locally controlled design with an ideal, lag1 or lag2 actuator, internal
  // units: (*gradient)[i] = {d metrics[i]/d cv, d metrics[i]/d ca}. Exact
  // derivatives of the metric as computed on design.grid (same PSDs, same
  // quadrature). `values`, if given, receives the metrics themselves. False
  // when unsupported or the evaluation fails.
  static bool DesignGainGradients(const VehicleDesign& design,
                                  const std::vector<std::string>& metrics,
                                  std::vector<std::array<double, 2>>* gradient,
                                  std::vector<double>* values = nullptr);

 private:
  VehicleSpectraAdapter spectra_;
};

}  // namespace railopt::vehicle
