// The `modes` model: the modal frequencies, damping ratios and dominant DOF
// of the 15-DOF lateral car below modes.f_max_hz, with its critical speed
// (thesis 2.4, Figure 2.4.2).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <railopt/vehicle/eigen_analysis.h>
#include <railopt/vehicle/lateral_model.h>
#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {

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
