// Study kind "profile": wheel/rail contact data (signal/profile.h: rolling
// radii and, optionally, contact angles against the wheelset's lateral shift) to
// the effective conicity (eq 2.3.1) and contact-angle constant (eq 2.3.2) over a
// range of shift amplitudes, and their values at a stated amplitude as metrics.
// docs/study-files.md "profile":
//
//   [study]
//   kind = "profile"
//   [[data]]
//   file = "amcoach-wheelset.csv"   # wheelset_displacement_in, rolling_radius_left_in, ...
//   name = "amcoach"                # the case name; default: the file's stem
//   [[data]]                        # or the wheel and rail profile shapes
//   file = "wheel.csv"              # lateral_in, radius_in (signal/contact_geometry.h)
//   rail = "rail.csv"               # lateral_in, height_in
//   [profile]
//   amplitude_in = 0.25             # the metrics' tread range: -amplitude .. +amplitude
//   half_gauge_in = 28.2            # a of eq 2.3.2 (Table 2.4.1: 2.35 ft)
//   fit_intercept = true            # fit an offset of the difference too
//   shift_max_in = 0.5              # shapes: the contact table's shifts, -max .. +max
//   shift_step_in = 0.01            #   by this step
//
// Result: one case per [[data]]. Metrics: conicity, conicity_std_error,
// conicity_two_extremes (the thesis' average of the two ends), conicity_points,
// and with contact angles contact_angle_constant and its _std_error. Table
// "linearization": amplitude_in, then conicity, conicity_std_error and
// contact_angle_constant (NaN without angles) fitted over -A .. +A for every
// amplitude A of the profile's own shifts that holds enough points.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/runner/study/study_kind.h>
#include <railopt/signal/profile.h>

namespace railopt::runner {

struct ProfileData {
  std::string file;  // resolved against the study file: contact table, or the wheel's shape
  std::string name;
  std::string rail;  // the rail's shape (then `file` is the wheel's); empty: a contact table
};

struct ProfileSpec final : StudySpec {
  std::vector<ProfileData> data;
  double amplitude_in = 0.25;
  double half_gauge_in = 28.2;
  bool fit_intercept = true;
  // Shapes (wheel and rail files): the contact table's shifts, -max .. +max by step, in.
  double shift_max_in = 0.5;
  double shift_step_in = 0.01;
};

// Throws UserError naming the file, line and key.
std::unique_ptr<ProfileSpec> ParseProfileStudy(const StudySource& source,
                                               const RunOptions& options);

// Throws CsvError for bad profile data, UserError (naming the profile file and
// [profile] amplitude_in) when the stated amplitude holds too few points.
StudyResult RunProfileStudy(const ProfileSpec& spec);

}  // namespace railopt::runner
