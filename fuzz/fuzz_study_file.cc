// Fuzz target: a study file of any kind, TOML text -> study spec
// (runner::ParseStudy). Parse only: nothing is evaluated.
//
// The text is written to a scratch folder that mirrors studies/ (a symlink per
// entry), so that the references of a study (`model = "vehicle.toml"`,
// `include = ["data/table-4.5.1.toml"]`, data files) resolve as they do for
// the committed studies, and so that the kinds that read their study file by
// path (evaluate, identify) read the fuzzed text too. The repository is never
// written.
#include <filesystem>
#include <fstream>

#include "harness.h"
#include <railopt/runner/study/study_kind.h>
#if HAVE_RAILOPT_IDENTIFY
#include <railopt/runner/kinds/identify/identify_study.h>
#endif
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;

const std::string& StudyPath() {
  static const railopt::fuzz::TempDir dir("railopt-fuzz-study");
  static const std::string path = [] {
    for (const auto& entry : fs::directory_iterator(fs::path(RAILOPT_SOURCE_DIR) / "studies")) {
      fs::create_directory_symlink(entry.path(), fs::path(dir.path()) / entry.path().filename());
    }
    // The data of the seed studies of the kinds without a committed study.
    fs::create_directory_symlink(fs::path(RAILOPT_SOURCE_DIR) / "fuzz" / "data",
                                 fs::path(dir.path()) / "fuzz-data");
    return (fs::path(dir.path()) / "fuzz-study.toml").string();
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  railopt::runner::StudySource source{StudyPath(), std::string(railopt::fuzz::Text(data, size))};
  {
    std::ofstream out(source.path, std::ios::binary | std::ios::trunc);
    out << source.text;
  }
  railopt::runner::RunOptions options;
  options.show_progress = false;
  options.threads = 1;
  railopt::fuzz::AcceptUserErrors([&] {
    (void)railopt::runner::ParseStudy(source, options);
#if HAVE_RAILOPT_IDENTIFY
    // The identify kind's Parse defers its reading to Run: read it all here.
    if (railopt::runner::StudyKindName(source) == "identify") {
      railopt::runner::CheckIdentifyStudy(source.path, options);
    }
#endif
  });
  return 0;
}
