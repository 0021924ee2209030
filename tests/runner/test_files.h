// Writes small study files into a fresh temporary folder for one test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace railopt::testing {

class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("railopt-test-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string Write(const std::string& name, const std::string& content) const {
    const auto file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << content;
    return file.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

inline const char* kOscillatorStudy = R"(# a test study
[study]
model = "oscillator"
name = "osc"

[oscillator]
mass = 1200.0
stiffness = 2500.0
damping = 200.0

[excitation]
force_psd = 1.0e4
)";

// Writes the oscillator model study as osc.toml and `text` as `name` beside
// it (a study that varies or reproduces osc.toml); returns the study's path.
inline std::string WriteOscillatorStudy(const TempDir& dir, const std::string& name,
                                        const std::string& text) {
  dir.Write("osc.toml", kOscillatorStudy);
  return dir.Write(name, text);
}

}  // namespace railopt::testing
