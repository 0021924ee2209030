#include <railopt/signal/time_history.h>

#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace railopt::signal {
namespace {

using testing::ExpectCsvError;

constexpr char kGoodHistoryCsv[] =
    "# Amcoach, 80 mph\n"
    "time_s,front_accel_g,rear_accel_g,string_pot_in\n"
    "0.000,0.010,-0.020,0.10\n"
    "0.005,0.011,-0.021,0.11\n"
    "0.010,0.012,-0.022,0.12\n"
    "0.015,0.013,-0.023,0.13\n";

TEST(TimeHistoryTest, ReadsChannelsInTheirUnitsAndTheSampleRate) {
  const TimeHistory history = ParseTimeHistoryCsv(kGoodHistoryCsv, "run.csv");
  EXPECT_EQ(history.source, "run.csv");
  ASSERT_EQ(history.size(), 4u);
  EXPECT_NEAR(history.sample_rate_hz, 200.0, 1e-9);
  EXPECT_NEAR(history.duration_s(), 0.02, 1e-12);
  EXPECT_EQ(history.header_line, 2);
  ASSERT_EQ(history.channels.size(), 3u);
  EXPECT_EQ(history.channels[0].column.name, "front_accel_g");
  EXPECT_EQ(history.channels[2].column.quantity, "string_pot");
  EXPECT_EQ(history.channels[2].column_index, 4);
  EXPECT_DOUBLE_EQ(history.channels[1].values[3], -0.023);
  ASSERT_NE(history.Find("rear_accel"), nullptr);
  EXPECT_EQ(history.Find("rear_accel_g"), history.Find("rear_accel"));
  EXPECT_EQ(history.Find("cg_accel"), nullptr);
}

TEST(TimeHistoryTest, ConvertsTimeAndChannelsOnRequest) {
  const TimeHistory history =
      ParseTimeHistoryCsv("time_ms,front_accel_g,pot_mm\n0,1,25.4\n10,2,50.8\n20,3,0\n", "ms.csv");
  EXPECT_NEAR(history.time_s[2], 0.02, 1e-15);
  EXPECT_NEAR(history.sample_rate_hz, 100.0, 1e-9);
  const std::vector<double> accel = ChannelValues(history, "front_accel_in/s^2");
  EXPECT_NEAR(accel[1], 2.0 * 386.08858, 1e-4);
  const std::vector<double> pot = ChannelValues(history, "pot_in");
  EXPECT_NEAR(pot[0], 1.0, 1e-12);
  EXPECT_NEAR(pot[1], 2.0, 1e-12);
  // Asking for the channel in a unit of another dimension is "wrong units", at the
  // header line and the column of the channel.
  ExpectCsvError([&] { ChannelValues(history, "front_accel_in"); }, "ms.csv", 1, 2, "wrong units");
  ExpectCsvError([&] { ChannelValues(history, "rear_accel_g"); }, "ms.csv", 0, 0,
                 "no channel 'rear_accel'");
}

TEST(TimeHistoryTest, EveryBadTimeOrHeaderIsNamed) {
  auto parse = [](const std::string& text) {
    return [text] { ParseTimeHistoryCsv(text, "ride.csv"); };
  };
  // Non-monotonic time, with the previous line in the message.
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.01,1\n0.005,1\n0.02,1\n"), "ride.csv", 4, 1,
                 "time not increasing: 0.005 after 0.01 on line 3");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.01,1\n0.01,1\n"), "ride.csv", 4, 1,
                 "time not increasing");
  // A gap (a lost sample) and an irregular step.
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.01,1\n0.02,1\n0.04,1\n0.05,1\n"), "ride.csv", 5, 1,
                 "gap in time: step 0.02 s from line 4, the sampling interval is 0.01 s");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.01,1\n0.02,1\n0.025,1\n0.035,1\n0.045,1\n"), "ride.csv",
                 5, 1, "irregular sampling");
  // Header: time first with a time unit, channels with known units.
  ExpectCsvError(parse("t,a_g\n0,1\n0.1,1\n"), "ride.csv", 1, 1, "first column must be the time");
  ExpectCsvError(parse("time_in,a_g\n0,1\n0.1,1\n"), "ride.csv", 1, 1,
                 "wrong units: 'in' is not a time unit");
  ExpectCsvError(parse("a_g,time_s\n0,1\n0.1,1\n"), "ride.csv", 1, 1, "first column");
  ExpectCsvError(parse("time_s,front_accel\n0,1\n0.1,1\n"), "ride.csv", 1, 2,
                 "column 2 'front_accel': unknown unit 'accel'");
  ExpectCsvError(parse("time_s,front\n0,1\n0.1,1\n"), "ride.csv", 1, 2, "no unit");
  ExpectCsvError(parse("time_s,a_g,a_in\n0,1,1\n0.1,1,1\n"), "ride.csv", 1, 3,
                 "quantity 'a' also in column 2");
  ExpectCsvError(parse("time_s\n0\n0.1\n"), "ride.csv", 1, 0, "no channel");
  // Too short, NaN, empty, ragged (the table layer, through this reader).
  ExpectCsvError(parse("time_s,a_g\n0,1\n"), "ride.csv", 2, 0, "too short: 1 samples");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,NaN\n"), "ride.csv", 3, 2, "NaN cell");
  ExpectCsvError(parse("time_s,a_g\n0,1\n,1\n"), "ride.csv", 3, 1, "empty cell");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,1,2\n"), "ride.csv", 3, 0, "ragged row");
}

TEST(TimeHistoryTest, WritesAndReadsBackAFile) {
  const testing::TempDir dir;
  TimeHistory history = ParseTimeHistoryCsv(kGoodHistoryCsv, "run.csv");
  const std::string path = dir.File("out.csv");
  WriteTimeHistoryCsv(path, history, {"synthetic"});
  const TimeHistory back = ReadTimeHistoryCsv(path);
  EXPECT_EQ(back.source, path);
  ASSERT_EQ(back.size(), history.size());
  ASSERT_EQ(back.channels.size(), 3u);
  for (size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(back.channels[c].column.name, history.channels[c].column.name);
    for (size_t r = 0; r < back.size(); ++r) {
      EXPECT_DOUBLE_EQ(back.channels[c].values[r], history.channels[c].values[r]);
    }
  }
  EXPECT_NEAR(back.sample_rate_hz, 200.0, 1e-6);
  EXPECT_EQ(back.header_line, 2);  // the comment comes first
  // A file error names the path.
  const std::string bad = dir.Write("bad.csv", "time_s,a_g\n0,1\n0.1,\n");
  ExpectCsvError([&] { ReadTimeHistoryCsv(bad); }, bad, 3, 2, "empty cell");
}

}  // namespace
}  // namespace railopt::signal
