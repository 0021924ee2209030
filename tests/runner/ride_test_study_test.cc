// The `ride-test` study kind (include/railopt/runner/kinds/ride_test/ride_test_study.h): the metric
// and file contracts, the bad-data errors (file, line, column; exit 2 from the binary) and the
// report's spectra section.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "test_files.h"
#include <railopt/runner/report/report.h>
#include <railopt/runner/study/output.h>
#include <railopt/runner/study/run.h>
#include <railopt/signal/measured_psd.h>
#include <railopt/signal/time_history.h>

namespace railopt::runner {
namespace {

using railopt::testing::TempDir;

// 120 s at 200 Hz: a lateral acceleration in g (1 Hz tone over noise), one in
// m/s^2, and a stroke in inches.
std::string RecordCsv(size_t samples = 24000) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::ostringstream csv;
  csv << "# synthetic\ntime_s,front_accel_g,rear_accel_m/s^2,string_pot_in\n";
  for (size_t i = 0; i < samples; ++i) {
    const double t = static_cast<double>(i) / 200.0;
    csv << t << "," << 0.01 * std::sin(2 * std::numbers::pi * t) + 0.002 * normal(rng) << ","
        << 0.05 * normal(rng) << "," << 0.1 * normal(rng) << "\n";
  }
  return csv.str();
}

std::string Study(const std::string& data_entries, const std::string& extra = "") {
  return "[study]\nkind = \"ride-test\"\nname = \"rt\"\n" + data_entries +
         "[welch]\nresolution_hz = 0.5\naverages = 20\n" + extra;
}

const double* MetricOf(const CaseResult& c, const std::string& name) {
  return c.evaluation.metrics.Find(name);
}

TEST(RideTestStudy, MetricsAndPsdFilesFollowTheContract) {
  TempDir dir;
  dir.Write("run-a.csv", RecordCsv());
  const std::string path =
      dir.Write("rt.toml", Study("[[data]]\nfile = \"run-a.csv\"\nname = \"80mph\"\n"
                                 "[[data]]\nfile = \"run-a.csv\"\nname = \"60mph\"\n"
                                 "channels = [\"front_accel_in/s^2\", \"string_pot_in\"]\n"));
  RunOptions options;
  options.show_progress = false;
  const StudyResult result = RunStudy(path, options);
  ASSERT_EQ(result.kind_name(), "ride-test");
  ASSERT_EQ(result.cases.size(), 2u);
  const CaseResult& a = result.cases[0];
  EXPECT_EQ(a.name, "80mph");
  for (const char* m :
       {"rms_front_accel_g", "rms_rear_accel_m/s^2", "rms_string_pot_in",
        "iso2631_wd_rms_front_accel_m_s2", "en12299_nmv_front_accel", "sperling_wz_front_accel",
        "iso2631_wd_rms_rear_accel_m_s2", "en12299_nmv_rear_accel", "sperling_wz_rear_accel"}) {
    ASSERT_NE(MetricOf(a, m), nullptr) << m;
    EXPECT_TRUE(std::isfinite(*MetricOf(a, m))) << m;
  }
  EXPECT_EQ(MetricOf(a, "en12299_nmv_string_pot"), nullptr);  // not an acceleration
  EXPECT_EQ(*MetricOf(a, "welch_segments"), 20.0);  // averages = 20: exactly 20, no overlap
  EXPECT_NEAR(*MetricOf(a, "welch_edof"), 40.0, 1e-9);
  // The 1 Hz tone of 0.01 g dominates: rms ~ 0.01 / sqrt 2 g.
  EXPECT_NEAR(*MetricOf(a, "rms_front_accel_g"), 0.01 / std::sqrt(2.0), 0.001);
  // The second run asked for the front channel in in/s^2: converted.
  const CaseResult& b = result.cases[1];
  ASSERT_NE(MetricOf(b, "rms_front_accel_in/s^2"), nullptr);
  EXPECT_NEAR(*MetricOf(b, "rms_front_accel_in/s^2"),
              *MetricOf(a, "rms_front_accel_g") * 9.80665 / 0.0254, 1e-6);
  EXPECT_NEAR(*MetricOf(b, "en12299_nmv_front_accel"), *MetricOf(a, "en12299_nmv_front_accel"),
              1e-9);
  EXPECT_EQ(MetricOf(b, "rms_rear_accel_m/s^2"), nullptr);  // not selected

  const std::string out = dir.path() + "/out";
  WriteOutputs(result, out, "railopt run rt.toml");
  const signal::MeasuredPsd psd = signal::ReadMeasuredPsdCsv(out + "/80mph-psd.csv");
  EXPECT_EQ(psd.averages, 20.0);
  EXPECT_NEAR(psd.edof, 40.0, 1e-6);
  ASSERT_EQ(psd.channels.size(), 3u);
  EXPECT_EQ(psd.channels[0].column.name, "front_accel_g");
  EXPECT_NEAR(psd.frequency_hz.front(), 1.0, 1e-9);  // bin 2 of 0.5 Hz: the first reliable
  EXPECT_TRUE(std::filesystem::exists(out + "/80mph-third_octave.csv"));
  // The band file: the same bins, the 95 % chi-square band for nu = 40, [0.674, 1.637] x S.
  const signal::MeasuredPsd band = signal::ReadMeasuredPsdCsv(out + "/80mph-psd_band.csv");
  ASSERT_EQ(band.frequency_hz, psd.frequency_hz);
  const signal::Channel* lower = band.Find("front_accel_lower_g");
  const signal::Channel* upper = band.Find("front_accel_upper_g");
  ASSERT_NE(lower, nullptr);
  ASSERT_NE(upper, nullptr);
  for (size_t k = 0; k < psd.frequency_hz.size(); k += 10) {
    const double s = psd.channels[0].values[k];
    EXPECT_NEAR(lower->values[k] / s, 0.674, 1e-3) << k;
    EXPECT_NEAR(upper->values[k] / s, 1.637, 1e-3) << k;
  }
}

TEST(RideTestStudy, ReportShowsSpectraWithBandsAndThirdOctaveBars) {
  TempDir dir;
  dir.Write("run-a.csv", RecordCsv());
  const std::string path = dir.Write("rt.toml", Study("[[data]]\nfile = \"run-a.csv\"\n"));
  RunOptions options;
  options.show_progress = false;
  const StudyResult result = RunStudy(path, options);
  const std::string out = dir.path() + "/out";
  WriteOutputs(result, out, "railopt run rt.toml");
  WriteReport(out, ReportOptions{});
  const std::string page = railopt::testing::ReadText(out + "/report.html");
  EXPECT_NE(page.find("id=\"spectra\""), std::string::npos);
  EXPECT_NE(page.find("run-a: front_accel"), std::string::npos);
  EXPECT_NE(page.find("95 % band"), std::string::npos);
  EXPECT_NE(page.find("run-a: 1/3-octave band rms"), std::string::npos);
  EXPECT_NE(page.find("ISO 2631 (1974) reduced comfort, 1 h"), std::string::npos);
  EXPECT_EQ(page.find(">nan<"), std::string::npos);
}

// The segments [welch] picks (docs/study-files.md "[welch]") on a 120 s, 200 Hz record.
double Segments(const std::string& welch) {
  TempDir dir;
  dir.Write("a.csv", RecordCsv());
  const std::string path = dir.Write(
      "rt.toml", "[study]\nkind = \"ride-test\"\n[[data]]\nfile = \"a.csv\"\n[welch]\n" + welch);
  RunOptions options;
  options.show_progress = false;
  return RunStudy(path, options).cases.front().evaluation.metrics.Get("welch_segments");
}

TEST(RideTestStudy, WelchSectionPicksTheSegments) {
  EXPECT_EQ(Segments("resolution_hz = 0.5\naverages = 20\n"), 20.0);  // 2 s each, no overlap
  EXPECT_EQ(Segments("segment_s = 2.0\noverlap = 0.5\n"), 119.0);     // all that fit at 50 %
  EXPECT_EQ(Segments("segment_s = 2.0\naverages = 30\noverlap = 0.5\n"), 30.0);
  EXPECT_EQ(Segments("segment_s = 2.0\n"), 119.0);  // neither: 50 %
  EXPECT_EQ(Segments("segment_s = 2.0\noverlap = 0.0\n"), 60.0);
  TempDir dir;
  dir.Write("a.csv", RecordCsv(100));
  for (const char* bad :
       {"resolution_hz = 0.5\nsegment_s = 2.0\n", "averages = 0\n", "overlap = 0.95\n",
        "window = \"kaiser\"\n", "detrend = \"cubic\"\n", "colour = 1\n"}) {
    const std::string path = dir.Write(
        "bad.toml",
        "[study]\nkind = \"ride-test\"\n[[data]]\nfile = \"a.csv\"\n[welch]\n" + std::string(bad));
    RunOptions options;
    EXPECT_THROW(RunStudy(path, options), UserError) << bad;
    try {
      RunStudy(path, options);
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.toml:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("welch."), std::string::npos) << e.what();
    }
  }
}

struct Outcome {
  int exit_code;
  std::string err;
};

Outcome RunBinary(const std::string& study, const TempDir& dir) {
  const std::string err_file = dir.path() + "/stderr.txt";
  const std::string command =
      std::string(RAILOPT_BINARY) + " run " + study + " > /dev/null 2>" + err_file;
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, railopt::testing::ReadText(err_file)};
}

void ExpectBadData(const std::string& csv, const std::string& data_entry,
                   const std::string& fragment) {
  TempDir dir;
  dir.Write("bad.csv", csv);
  const std::string path = dir.Write("rt.toml", Study(data_entry));
  const Outcome outcome = RunBinary(path, dir);
  EXPECT_EQ(outcome.exit_code, 2) << outcome.err;
  EXPECT_NE(outcome.err.find(fragment), std::string::npos) << outcome.err;
}

TEST(RideTestStudy, BadDataNamesFileLineAndColumnAndExitsTwo) {
  const std::string entry = "[[data]]\nfile = \"bad.csv\"\n";
  const std::string head = "time_s,front_accel_g\n";
  ExpectBadData(head + "0,0.1\n0.005,nan\n0.01,0.2\n", entry,
                "bad.csv:3: column 2 'front_accel_g'");
  ExpectBadData(head + "0,0.1\n0.01,0.1\n0.005,0.2\n", entry, "bad.csv:4: column 1 'time_s'");
  ExpectBadData(head + "0,0.1\n0.005,0.1\n0.02,0.2\n0.025,0.1\n", entry, "gap");
  ExpectBadData("time_s,front_accel\n0,0.1\n0.005,0.1\n", entry,
                "bad.csv:1: column 2 'front_accel': unknown unit");
  ExpectBadData("time_s,front\n0,0.1\n0.005,0.1\n", entry, "no unit in column name");
  // Too few samples for 0.5 Hz x 20 averages (8000 samples): the last line, time column.
  ExpectBadData(RecordCsv(7999), entry, "bad.csv:8001: column 1 'time'");
  // A channel the study names but the file lacks: the channels it has.
  ExpectBadData(RecordCsv(), entry + "channels = [\"cg_accel_g\"]\n",
                "no channel 'cg_accel_g' in the file; it has 'front_accel_g' "
                "'rear_accel_m/s^2' 'string_pot_in'");
  // A channel asked for in a unit of another dimension.
  ExpectBadData(RecordCsv(), entry + "channels = [\"string_pot_s\"]\n", "wrong units");
}

TEST(RideTestStudy, StudyChannelWithoutUnitIsAStudyError) {
  TempDir dir;
  dir.Write("a.csv", RecordCsv(100));
  const std::string path =
      dir.Write("rt.toml", Study("[[data]]\nfile = \"a.csv\"\nchannels = [\"front_accel\"]\n"));
  const Outcome outcome = RunBinary(path, dir);
  EXPECT_EQ(outcome.exit_code, 2);
  EXPECT_NE(outcome.err.find("rt.toml:6: key 'data[0].channels'"), std::string::npos)
      << outcome.err;
}

}  // namespace
}  // namespace railopt::runner
