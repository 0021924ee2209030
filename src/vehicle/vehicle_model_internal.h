// Internal to the vehicle library: what the files of the `vehicle` and `modes`
// models share (vehicle_schema.cc, vehicle_parameters.cc,
// vehicle_validation.cc, vehicle_metrics.cc, vehicle_model.cc,
// vehicle_gradients.cc, modes_model.cc). Not part of the library's API.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <railopt/core/enum_names.h>
#include <railopt/model/model.h>
#include <railopt/model/parameter.h>
#include <railopt/pneumatic/linear_actuator.h>
#include <railopt/ride/spectrum.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle::internal {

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
// The Table 3.4.1 keys, in the schema's order.
std::span<const VehicleKey> VehicleKeys();

// actuator.dynamics, read once (ReadActuatorDynamics) and passed on.
using ActuatorDynamics = Actuator::Kind;
inline ActuatorDynamics ReadActuatorDynamics(const ParameterSet& ps) {
  return ps.Choice<Actuator::Kind>("actuator.dynamics");
}
// The key's spelling of a choice (for messages).
inline const char* ActuatorDynamicsName(ActuatorDynamics dynamics) {
  return EnumToName(EnumNames(dynamics), dynamics);
}

// track.kind: the FRA analytic PSDs or a measured table (eqs 3.4.6-3.4.7).
enum class TrackKind { kFra, kMeasured };
inline constexpr EnumName<TrackKind> kTrackKindNames[] = {{TrackKind::kFra, "fra"},
                                                          {TrackKind::kMeasured, "measured"}};
constexpr std::span<const EnumName<TrackKind>> EnumNames(TrackKind) { return kTrackKindNames; }

// control.law: passive, or the local ride controller (section 3.2).
enum class ControlLaw { kPassive, kLocal };
inline constexpr EnumName<ControlLaw> kControlLawNames[] = {{ControlLaw::kPassive, "passive"},
                                                            {ControlLaw::kLocal, "local"}};
constexpr std::span<const EnumName<ControlLaw>> EnumNames(ControlLaw) { return kControlLawNames; }

// The file a path key names, or a UserError at the key that selected it.
const std::string& RequiredPath(const ParameterSet& ps, const std::string& path_key,
                                const std::string& selector_key);
// The effective conicity of wheelrail.profile_file (eq 2.3.1) over
// +-wheelrail.amplitude; UserError naming the file or the key.
double ProfileConicity(const ParameterSet& ps);
// The linearized actuator as installed: its line volume in the dead volume.
pneumatic::LinearActuatorOptions InstalledLinearActuator(const ParameterSet& ps);

// The declared metric list of the `vehicle` model, shared by every
// evaluation's Metrics (they report it in this order).
const std::shared_ptr<const Metrics::NameList>& VehicleMetricNames();
// rms of a one-sided PSD on the log grid `f` (the metrics' quadrature).
double Rms(const std::vector<double>& f, const std::vector<double>& psd);
// rms accelerations, strokes, actuator forces and velocities, and the power
// of eq 3.4.17.
void AddMotionMetrics(const std::vector<double>& f, const VehicleSpectra& s, Metrics* metrics);
// The critical speed, of a pneumatic car at its converged valve gain.
double CriticalSpeedMph(const VehicleDesign& d, const PneumaticCarSolution& pn);
// Ride indices on accelerations in in/s^2 (the ride library's unit); the two
// carbody-end spectra are returned for the tables.
void AddRideMetrics(const std::vector<double>& f, const VehicleSpectra& s, ride::Spectrum* front,
                    ride::Spectrum* rear, Metrics* metrics);
// The actuator figures of an ideal, lag or measured actuator: a lag's -3 dB
// bandwidth (absent for the ideal and measured ones) and no valve, flow or power.
void AddActuatorMetrics(const Actuator& actuator, Metrics* mt);
// The output PSDs, and the 1/3-octave band rms (Figures 3.4.4, 3.4.8) with the
// ISO 1974 boundaries.
void AddSpectraTables(const std::vector<double>& f, const VehicleSpectra& s,
                      const ride::Spectrum& front, const ride::Spectrum& rear,
                      std::vector<Table>* tables);

}  // namespace railopt::vehicle::internal
