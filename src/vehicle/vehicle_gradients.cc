// Exact gain gradients of the `vehicle` model's metrics: d metric / d C_v and
// d metric / d C_a of the local controller (section 3.2), on the metrics' own
// grid and quadrature, for gradient-based optimizers.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/core/units.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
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
      const double c = 2.0 * 3.0 * std::sqrt(2.0 / units::kPi) * 12.0 / units::kInLbfPerSecPerKw;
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

}  // namespace railopt::vehicle
