// The [welch] section of a study file: how the PSDs of time histories are
// computed (ride-test studies; identify studies fed with time histories).
// docs/study-files.md "[welch]".
//
//   [welch]
//   resolution_hz = 0.2     # or segment_s = 5.0 (one of the two): the segment length
//   averages = 20           # the number of segments, or
//   overlap = 0.5           # the fraction of a segment shared with the next
//   window = "hann"         # "hann" | "hamming" | "rectangular"
//   detrend = "mean"        # "mean" | "linear" | "none"
//
// The segments: `averages` alone takes exactly that many non-overlapping
// segments from the start of the record (the thesis' 20 independent averages);
// `overlap` alone every segment that fits at that overlap; both, exactly
// `averages` segments at that overlap; neither, every segment at 50 % overlap.
// A record with fewer than `averages` segments is too short (an error naming
// the file, its last line and the time column).
#pragma once

#include <toml++/toml.h>
#include <string>

#include <railopt/signal/welch.h>

namespace railopt::runner {

// The options of `welch` (nullptr: no [welch] section, the defaults). Throws
// UserError naming the file, line and key for a bad key or value.
signal::WelchOptions ParseWelchSection(const std::string& path, const toml::table* welch);

}  // namespace railopt::runner
