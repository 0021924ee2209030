// Helpers shared by the signal tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include <railopt/signal/csv.h>

namespace railopt::signal::testing {

// Runs `parse` and expects a CsvError at (line, column) whose message names the
// file label and contains `fragment`.
inline void ExpectCsvError(const std::function<void()>& parse, const std::string& file, int line,
                           int column, const std::string& fragment) {
  try {
    parse();
    ADD_FAILURE() << "no error; expected '" << fragment << "'";
  } catch (const CsvError& error) {
    const std::string what = error.what();
    EXPECT_EQ(error.file(), file) << what;
    EXPECT_EQ(error.line(), line) << what;
    EXPECT_EQ(error.column(), column) << what;
    EXPECT_NE(what.find(file + (line > 0 ? ":" + std::to_string(line) : std::string())),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

// A fresh directory under the system temp dir, removed with the object.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("railopt-signal-" + std::string(info->test_suite_name()) + "-" + info->name() + "-" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(File(name)) << text;
    return File(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace railopt::signal::testing
