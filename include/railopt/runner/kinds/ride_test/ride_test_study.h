// Study kind "ride-test": measured time histories to Welch PSDs with their
// chi-square bands, rms and 1/3-octave band rms per channel, and the comfort
// indices of the acceleration channels (signal/ride_test.h). The study-file
// shape is in docs/study-files.md "ride-test":
//
//   [study]
//   kind = "ride-test"
//   [[data]]
//   file = "amcoach-80mph.csv"   # time history (signal/time_history.h)
//   name = "80mph"               # the case name; default: the file's stem
//   channels = ["front_accel_g"] # optional: these channels, converted to these units
//   [welch]                      # include/railopt/runner/data/welch_section.h
//   resolution_hz = 0.2
//   averages = 20
//   [indices]
//   iso2631 = true               # iso2631_wd_rms_Q_m_s2
//   en12299 = true               # en12299_nmv_Q
//   sperling = true              # sperling_wz_Q
//
// Result: one case per [[data]], named by it. Metrics: rms_<column> per channel
// (the column's unit); the indices of each acceleration channel, Q its column
// name without the unit; the Welch plan (welch_segments, welch_edof,
// welch_resolution_hz, sample_rate_hz, record_s). Tables: "psd" (frequency_hz
// then one column per channel, in the measured-PSD format an identify study
// reads: "# averages" and "# edof" first, the bins of one dof), "third_octave"
// (band centres and edges, the band rms per channel in its unit, and the
// ISO 2631 1974 reduced-comfort boundaries for 1, 2.5 and 8 h in m/s^2,
// iso1974_rc_1h_m/s^2, iso1974_rc_2_5h_m/s^2, iso1974_rc_8h_m/s^2; NaN outside
// the standard's 1-80 Hz).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <railopt/runner/study/study_kind.h>
#include <railopt/signal/ride_test.h>

namespace railopt::runner {

// One [[data]] entry.
struct RideTestData {
  std::string file;  // resolved against the study file
  std::string name;
  std::vector<std::string> channels;  // "<quantity>_<unit>"; empty: every channel
};

struct RideTestSpec final : StudySpec {
  std::vector<RideTestData> data;
  signal::RideTestOptions options;
};

// Throws UserError naming the file, line and key for a bad study file or a data
// file that does not exist.
std::unique_ptr<RideTestSpec> ParseRideTest(const StudySource& source, const RunOptions& options);

// Reads and processes every [[data]] file. Throws CsvError (file, line, column)
// for bad data: non-monotonic time, a gap, NaN, a wrong or missing unit, a record
// too short for the Welch options, a channel missing from the file.
StudyResult RunRideTest(const RideTestSpec& spec, const RunOptions& options);

// The time history with only `channels` (each found by quantity and converted to
// the unit asked for, or, named without a unit, as the file has it; empty: all). CsvError at the
// header line naming the channels the file has when one is missing.
signal::TimeHistory SelectChannels(const signal::TimeHistory& history,
                                   const std::vector<std::string>& channels);

// The case of one entry: metrics and tables as described above.
CaseResult RideTestCase(const RideTestData& data, const signal::TimeHistory& history,
                        const signal::RideTestAnalysis& analysis,
                        const signal::RideTestOptions& options);

}  // namespace railopt::runner
