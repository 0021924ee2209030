#include <railopt/runner/data/welch_section.h>

#include <railopt/runner/study/toml_util.h>

namespace railopt::runner {
namespace {

// The segment length: resolution_hz or segment_s (not both).
void ParseSegmentLength(const std::string& path, const toml::table& welch,
                        signal::WelchOptions* options) {
  const toml::node* resolution = welch.get("resolution_hz");
  const toml::node* segment = welch.get("segment_s");
  if (resolution != nullptr && segment != nullptr) {
    throw UserError(Where(path, *segment), "welch.segment_s",
                    "give resolution_hz or segment_s, not both (resolution = 1 / segment)");
  }
  if (resolution != nullptr) {
    options->resolution_hz = GetNumber(path, welch, "resolution_hz", "welch.", true);
    if (!(options->resolution_hz > 0.0))
      throw UserError(Where(path, *resolution), "welch.resolution_hz", "must be > 0 Hz");
  }
  if (segment != nullptr) {
    const double seconds = GetNumber(path, welch, "segment_s", "welch.", true);
    if (!(seconds > 0.0))
      throw UserError(Where(path, *segment), "welch.segment_s", "must be > 0 s");
    options->resolution_hz = 1.0 / seconds;
  }
}

// The segments: averages and/or overlap (see the header).
void ParseSegments(const std::string& path, const toml::table& welch,
                   signal::WelchOptions* options) {
  const toml::node* averages = welch.get("averages");
  const toml::node* overlap = welch.get("overlap");
  options->overlap = averages != nullptr && overlap == nullptr ? 0.0 : 0.5;
  if (overlap != nullptr) {
    options->overlap = GetNumber(path, welch, "overlap", "welch.", true);
    if (!(options->overlap >= 0.0 && options->overlap <= 0.9))
      throw UserError(Where(path, *overlap), "welch.overlap", "must be in [0, 0.9]");
  }
  if (averages != nullptr) {
    const std::int64_t count = GetInteger(path, welch, "averages", "welch.", true);
    if (count < 1 || count > 100000)
      throw UserError(Where(path, *averages), "welch.averages", "must be an integer >= 1");
    options->min_segments = static_cast<int>(count);
    options->max_segments = static_cast<int>(count);
  }
}

}  // namespace

signal::WelchOptions ParseWelchSection(const std::string& path, const toml::table* welch) {
  signal::WelchOptions options;
  if (welch == nullptr) return options;
  CheckKeys(path, *welch, "welch.",
            {"resolution_hz", "segment_s", "averages", "overlap", "window", "detrend"});
  ParseSegmentLength(path, *welch, &options);
  ParseSegments(path, *welch, &options);
  options.window = GetChoice<signal::Window>(path, *welch, "window", "welch.", "hann",
                                             {{"hann", signal::Window::kHann},
                                              {"hamming", signal::Window::kHamming},
                                              {"rectangular", signal::Window::kRectangular}});
  options.detrend = GetChoice<signal::Detrend>(path, *welch, "detrend", "welch.", "mean",
                                               {{"mean", signal::Detrend::kMean},
                                                {"linear", signal::Detrend::kLinear},
                                                {"none", signal::Detrend::kNone}});
  std::string error;
  if (!options.IsValid(&error)) throw UserError(Where(path, *welch), "welch", error);
  return options;
}

}  // namespace railopt::runner
