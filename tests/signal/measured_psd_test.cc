#include <railopt/signal/measured_psd.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace railopt::signal {
namespace {

using testing::ExpectCsvError;

constexpr char kGoodPsdCsv[] =
    "# HP analyzer, 80 mph\n"
    "# averages = 20\n"
    "frequency_hz,front_accel_g,string_pot_in\n"
    "0.2,1e-4,0.01\n"
    "0.4,2e-4,0.02\n"
    "0.6,1e-4,0.00\n";

TEST(MeasuredPsdTest, ReadsColumnsAndAverages) {
  const MeasuredPsd psd = ParseMeasuredPsdCsv(kGoodPsdCsv, "psd.csv");
  EXPECT_EQ(psd.averages, 20.0);
  EXPECT_EQ(psd.edof, 40.0);  // 20 independent averages of chi-square(2)
  ASSERT_EQ(psd.frequency_hz.size(), 3u);
  EXPECT_DOUBLE_EQ(psd.frequency_hz[2], 0.6);
  ASSERT_EQ(psd.channels.size(), 2u);
  EXPECT_EQ(psd.channels[0].column.name, "front_accel_g");
  EXPECT_DOUBLE_EQ(psd.channels[0].values[1], 2e-4);
  EXPECT_NE(psd.Find("string_pot"), nullptr);
  // The caller may give the averages too; equal is fine.
  EXPECT_EQ(ParseMeasuredPsdCsv(kGoodPsdCsv, "psd.csv", {.averages = 20.0}).averages, 20.0);
  // Without the comment, the caller's number is used.
  const MeasuredPsd plain =
      ParseMeasuredPsdCsv("frequency_hz,a_g\n1,1\n2,1\n", "plain.csv", {.averages = 8.0});
  EXPECT_EQ(plain.edof, 16.0);
  // An edof comment (overlapped Welch output) sets the degrees of freedom.
  const MeasuredPsd welch = ParseMeasuredPsdCsv(
      "# averages = 39\n# edof = 72.5\nfrequency_hz,a_g\n1,1\n2,1\n", "welch.csv");
  EXPECT_EQ(welch.edof, 72.5);
}

TEST(MeasuredPsdTest, ConvertsThePsdWithTheSquaredFactor) {
  const MeasuredPsd psd = ParseMeasuredPsdCsv(kGoodPsdCsv, "psd.csv");
  const ride::Spectrum accel = PsdSpectrum(psd, "front_accel_in/s^2");
  EXPECT_NEAR(accel.psd[1], 2e-4 * 386.08858 * 386.08858, 1e-4);
  const ride::Spectrum pot = PsdSpectrum(psd, "string_pot_mm");
  EXPECT_NEAR(pot.psd[0], 0.01 * 25.4 * 25.4, 1e-10);
  ExpectCsvError([&] { PsdSpectrum(psd, "front_accel_in"); }, "psd.csv", 3, 2, "wrong units");
  ExpectCsvError([&] { PsdSpectrum(psd, "rear_accel_g"); }, "psd.csv", 0, 0, "no PSD column");
}

TEST(MeasuredPsdTest, EveryBadFileIsNamed) {
  auto parse = [](const std::string& text, MeasuredPsdReadOptions options = {.averages = 20.0}) {
    return [text, options] { ParseMeasuredPsdCsv(text, "psd.csv", options); };
  };
  ExpectCsvError(parse("freq,a_g\n1,1\n2,1\n"), "psd.csv", 1, 1, "first column must be");
  ExpectCsvError(parse("frequency_s,a_g\n1,1\n2,1\n"), "psd.csv", 1, 1,
                 "wrong units: 's' is not a frequency unit");
  ExpectCsvError(parse("frequency_hz,a\n1,1\n2,1\n"), "psd.csv", 1, 2, "no unit");
  ExpectCsvError(parse("frequency_hz\n1\n2\n"), "psd.csv", 1, 0, "no PSD column");
  ExpectCsvError(parse("frequency_hz,a_g\n1,1\n1,1\n"), "psd.csv", 3, 1,
                 "frequency not increasing");
  ExpectCsvError(parse("frequency_hz,a_g\n-1,1\n1,1\n"), "psd.csv", 2, 1, "negative frequency");
  ExpectCsvError(parse("frequency_hz,a_g\n1,1\n2,-1e-9\n"), "psd.csv", 3, 2, "negative PSD");
  ExpectCsvError(parse("frequency_hz,a_g\n1,1\n2,nan\n"), "psd.csv", 3, 2, "NaN");
  ExpectCsvError(parse("frequency_hz,a_g\n1,1\n"), "psd.csv", 2, 0, "too short");
  ExpectCsvError(parse("frequency_hz,a_g\n1,1\n2,1\n", {}), "psd.csv", 0, 0,
                 "number of averages unknown");
  ExpectCsvError(parse("# averages = 10\nfrequency_hz,a_g\n1,1\n2,1\n"), "psd.csv", 1, 0,
                 "the file says averages = 10 but the caller (study) says 20");
  ExpectCsvError(parse("# averages = many\nfrequency_hz,a_g\n1,1\n2,1\n", {}), "psd.csv", 1, 0,
                 "must be a number >= 1");
  ExpectCsvError(parse("# edof = 50\nfrequency_hz,a_g\n1,1\n2,1\n"), "psd.csv", 1, 0,
                 "must be a number in (0, 2 x averages = 40]");
}

TEST(MeasuredPsdTest, WriteReadRoundTrip) {
  const testing::TempDir dir;
  const std::string path = dir.File("psd.csv");
  WriteMeasuredPsdCsv(path, {0.0, 0.2, 0.4}, {"front_accel_g", "rear_accel_g"},
                      {{1e-5, 2e-5, 3e-5}, {4e-5, 5e-5, 6.25e-5}}, 39, 72.75, {"welch"});
  const MeasuredPsd psd = ReadMeasuredPsdCsv(path);
  EXPECT_EQ(psd.averages, 39.0);
  EXPECT_EQ(psd.edof, 72.75);
  ASSERT_EQ(psd.channels.size(), 2u);
  EXPECT_DOUBLE_EQ(psd.channels[1].values[2], 6.25e-5);
  EXPECT_DOUBLE_EQ(psd.frequency_hz[1], 0.2);
}

TEST(MeasuredPsdTest, FromWelchKeepsTheReliableBinsAndTheirDof) {
  std::string text = "time_s,front_accel_g,rear_accel_g\n";
  for (int t = 0; t < 800; ++t) {
    char line[96];
    std::snprintf(line, sizeof(line), "%.2f,%.6f,%.6f\n", t / 100.0, std::sin(0.7 * t),
                  std::cos(0.3 * t * t));
    text += line;
  }
  const TimeHistory history = ParseTimeHistoryCsv(text, "run.csv");
  WelchOptions options;
  options.resolution_hz = 100.0 / 64.0;
  const std::vector<PsdEstimate> estimates = WelchPsd(history, options);
  const MeasuredPsd psd = MeasuredPsdFromWelch(estimates, "run.csv");
  ASSERT_EQ(psd.channels.size(), 2u);
  EXPECT_EQ(psd.channels[1].column.name, "rear_accel_g");
  ASSERT_EQ(psd.frequency_hz.size(), 31u - 1u);  // bins 2..31 of 0..32
  EXPECT_DOUBLE_EQ(psd.frequency_hz.front(), 2.0 * 100.0 / 64.0);
  EXPECT_DOUBLE_EQ(psd.channels[0].values.front(), estimates[0].psd[2]);
  EXPECT_EQ(psd.averages, estimates[0].plan.segments);
  EXPECT_DOUBLE_EQ(psd.edof, estimates[0].plan.edof);
  // Written and read back, it is the same data.
  const testing::TempDir dir;
  const std::string path = dir.File("welch.csv");
  WriteMeasuredPsdCsv(path, psd.frequency_hz, {"front_accel_g", "rear_accel_g"},
                      {psd.channels[0].values, psd.channels[1].values}, psd.averages, psd.edof);
  const MeasuredPsd back = ReadMeasuredPsdCsv(path, {.averages = psd.averages});
  EXPECT_NEAR(back.edof / psd.edof, 1.0, 1e-9);
  EXPECT_NEAR(back.channels[1].values[5] / psd.channels[1].values[5], 1.0, 1e-9);
}

}  // namespace
}  // namespace railopt::signal
