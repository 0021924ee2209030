// Fuzz target: `railopt run --set KEY=VALUE`. Each line of the input is one
// --set argument, parsed by runner::ParseOverride as the CLI does and then
// resolved with the model study as `railopt run` does (runner::Resolve: the
// study's values, the overrides, the model's Validate), for the vehicle and
// the airmass models.
#include <string>
#include <vector>

#include "harness.h"
#include <railopt/runner/study/study_file.h>

namespace {

const std::vector<railopt::runner::ModelStudy>& ModelStudies() {
  static const auto* studies = new std::vector<railopt::runner::ModelStudy>{
      railopt::runner::LoadModelStudy(RAILOPT_SOURCE_DIR "/studies/vehicle.toml"),
      railopt::runner::LoadModelStudy(RAILOPT_SOURCE_DIR "/studies/airmass.toml")};
  return *studies;
}

std::vector<std::string> Lines(std::string_view text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find('\n', start), text.size());
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> sets = Lines(railopt::fuzz::Text(data, size));
  railopt::fuzz::AcceptUserErrors([&] {
    std::vector<railopt::runner::Assignment> overrides;
    for (const auto& text : sets) overrides.push_back(railopt::runner::ParseOverride(text));
    for (const auto& study : ModelStudies()) {
      railopt::fuzz::AcceptUserErrors([&] { (void)railopt::runner::Resolve(study, overrides); });
    }
  });
  return 0;
}
