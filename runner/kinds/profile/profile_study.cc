#include "profile_study.h"

#include <toml++/toml.h>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include <railopt/runner/data/data_entries.h>
#include <railopt/runner/study/toml_util.h>
#include <railopt/signal/contact_geometry.h>

namespace railopt::runner {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// [[data]]: `file` is the contact table, or with `rail` the wheel's profile shape.
std::vector<ProfileData> ParseProfileData(const std::string& path, const toml::table& root) {
  std::vector<ProfileData> data;
  for (const DataEntry& entry : ParseDataEntries(path, root, "profile", {"file", "name", "rail"})) {
    ProfileData d{entry.file, entry.name, ""};
    if (const toml::node* rail = entry.table->get("rail")) {
      d.rail = RelativeTo(path, GetString(path, *entry.table, "rail", entry.context, true));
      if (!std::filesystem::is_regular_file(d.rail))
        throw UserError(Where(path, *rail), entry.context + "rail", "file not found: " + d.rail);
    }
    data.push_back(std::move(d));
  }
  return data;
}

// A positive length of [profile], or its default.
double PositiveLength(const std::string& path, const toml::table& section, const char* key,
                      double fallback) {
  const double value = GetNumber(path, section, key, "profile.", false, fallback);
  if (!(value > 0.0))
    throw UserError(Where(path, *section.get(key)), std::string("profile.") + key,
                    "must be > 0 in");
  return value;
}

void ParseProfileSection(const std::string& path, const toml::table* section, ProfileSpec* spec) {
  if (section == nullptr) return;
  CheckKeys(path, *section, "profile.",
            {"amplitude_in", "half_gauge_in", "fit_intercept", "shift_max_in", "shift_step_in"});
  spec->amplitude_in = PositiveLength(path, *section, "amplitude_in", 0.25);
  spec->half_gauge_in = PositiveLength(path, *section, "half_gauge_in", 28.2);
  spec->shift_max_in = PositiveLength(path, *section, "shift_max_in", 0.5);
  spec->shift_step_in = PositiveLength(path, *section, "shift_step_in", 0.01);
  if (const toml::node* flag = section->get("fit_intercept")) {
    const auto value = flag->value<bool>();
    if (!value)
      throw UserError(Where(path, *flag), "profile.fit_intercept", "expected true or false");
    spec->fit_intercept = *value;
  }
}

signal::TreadRange RangeOf(double amplitude_in, bool fit_intercept) {
  return signal::TreadRange{-amplitude_in, amplitude_in, fit_intercept};
}

// The linearizations over -A .. +A for every shift amplitude A of the profile
// that holds enough points for the fit.
Table LinearizationTable(const signal::WheelRailProfile& profile, const ProfileSpec& spec) {
  std::set<double> amplitudes;
  for (double y : profile.wheelset_displacement_in) {
    if (y != 0.0) amplitudes.insert(std::abs(y));
  }
  Table table;
  table.name = "linearization";
  table.columns = {"amplitude_in", "conicity", "conicity_std_error", "contact_angle_constant"};
  table.data.resize(4);
  const bool angles = !profile.contact_angle_difference_rad.empty();
  for (double a : amplitudes) {
    const signal::TreadRange range = RangeOf(a * (1.0 + 1e-9), spec.fit_intercept);
    try {
      const signal::LinearizationFit fit = signal::EffectiveConicity(profile, range);
      table.data[0].push_back(a);
      table.data[1].push_back(fit.value);
      table.data[2].push_back(fit.std_error);
      table.data[3].push_back(
          angles ? signal::ContactAngleConstant(profile, spec.half_gauge_in, range).value : kNaN);
    } catch (const UserError&) {  // too few points inside this amplitude: not a row
    }
  }
  return table;
}

CaseResult ProfileCase(const ProfileData& data, const ProfileSpec& spec) {
  const signal::WheelRailProfile profile =
      data.rail.empty() ? signal::ReadProfileCsv(data.file)
                        : signal::ContactTable(signal::ReadWheelShapeCsv(data.file),
                                               signal::ReadRailShapeCsv(data.rail),
                                               spec.shift_max_in, spec.shift_step_in);
  const signal::TreadRange range = RangeOf(spec.amplitude_in, spec.fit_intercept);
  CaseResult c;
  c.name = data.name;
  c.model_name = "profile";
  c.inputs.emplace_back("file", ParameterValue(data.file));
  if (!data.rail.empty()) c.inputs.emplace_back("rail", ParameterValue(data.rail));
  Metrics& m = c.evaluation.metrics;
  m.Add("amplitude_in", spec.amplitude_in);
  try {
    const signal::LinearizationFit conicity = signal::EffectiveConicity(profile, range);
    m.Add("conicity", conicity.value);
    m.Add("conicity_std_error", conicity.std_error);
    m.Add("conicity_two_extremes", conicity.two_extremes);
    m.Add("conicity_points", conicity.points);
    if (!profile.contact_angle_difference_rad.empty()) {
      const signal::LinearizationFit delta =
          signal::ContactAngleConstant(profile, spec.half_gauge_in, range);
      m.Add("contact_angle_constant", delta.value);
      m.Add("contact_angle_constant_std_error", delta.std_error);
    }
  } catch (const UserError& error) {
    throw UserError(SourceLocation{spec.source.path, 0}, "profile.amplitude_in",
                    error.message() + " (" + data.file + ")");
  }
  c.evaluation.tables.push_back(LinearizationTable(profile, spec));
  return c;
}

}  // namespace

std::unique_ptr<ProfileSpec> ParseProfileStudy(const StudySource& source,
                                               const RunOptions& options) {
  const std::string& path = source.path;
  auto spec = std::make_unique<ProfileSpec>();
  const toml::table root =
      ParseDataStudy(source, options, {"study", "data", "profile"}, spec.get());
  spec->data = ParseProfileData(path, root);
  ParseProfileSection(path, root["profile"].as_table(), spec.get());
  return spec;
}

StudyResult RunProfileStudy(const ProfileSpec& spec) {
  StudyResult result;
  result.path = spec.source.path;
  result.name = spec.name;
  result.title = spec.title;
  for (const ProfileData& data : spec.data) result.cases.push_back(ProfileCase(data, spec));
  return result;
}

}  // namespace railopt::runner
