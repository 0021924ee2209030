#include <railopt/signal/csv.h>

#include <string>

#include <gtest/gtest.h>

#include "test_util.h"

namespace railopt::signal {
namespace {

using testing::ExpectCsvError;

TEST(CsvTest, SplitColumnNameTakesTheUnitAfterTheLastUnderscore) {
  std::string error;
  auto column = SplitColumnName("front_accel_g", &error);
  ASSERT_TRUE(column) << error;
  EXPECT_EQ(column->quantity, "front_accel");
  EXPECT_EQ(column->unit, "g");
  EXPECT_NEAR(column->parsed.factor, 386.08858, 1e-5);  // in/s^2 per g
  column = SplitColumnName("front_accel_in/s^2", &error);
  ASSERT_TRUE(column) << error;
  EXPECT_EQ(column->quantity, "front_accel");
  EXPECT_DOUBLE_EQ(column->parsed.factor, 1.0);

  // Column names are lower case: "hz", "kw", "n" mean Hz, kW, N; "deg" is pi/180 rad.
  column = SplitColumnName("frequency_hz", &error);
  ASSERT_TRUE(column) << error;
  EXPECT_EQ(column->unit, "hz");
  EXPECT_EQ(column->parsed.dimension, (units::Dimension{0, 0, -1, 0}));
  column = SplitColumnName("force_kn", &error);
  ASSERT_TRUE(column) << error;
  EXPECT_NEAR(column->parsed.factor, 224.8089431, 1e-6);
  column = SplitColumnName("roll_rate_deg/s", &error);
  ASSERT_TRUE(column) << error;
  EXPECT_NEAR(column->parsed.factor, 3.14159265358979 / 180.0, 1e-15);
  EXPECT_EQ(column->parsed.dimension, (units::Dimension{0, 0, -1, 0}));
  EXPECT_FALSE(SplitColumnName("temperature_degx", &error));

  EXPECT_FALSE(SplitColumnName("front", &error));
  EXPECT_NE(error.find("no unit"), std::string::npos) << error;
  EXPECT_FALSE(SplitColumnName("front_", &error));
  EXPECT_FALSE(SplitColumnName("_g", &error));
  EXPECT_FALSE(SplitColumnName("front_accel", &error));
  EXPECT_NE(error.find("unknown unit 'accel'"), std::string::npos) << error;
}

TEST(CsvTest, ParsesCommentsMetadataBlankLinesAndCrlf) {
  const CsvTable table = ParseCsvTable(
      "# a comment\r\n  # averages = 20\r\n\r\ntime_s, a_g\r\n0, 1.5\r\n\r\n0.01,+2e-3\r\n",
      "mem.csv");
  EXPECT_EQ(table.header_line, 4);
  ASSERT_EQ(table.header.size(), 2u);
  EXPECT_EQ(table.header[1], "a_g");
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.lines[0], 5);
  EXPECT_EQ(table.lines[1], 7);
  EXPECT_DOUBLE_EQ(table.columns[1][1], 2e-3);
  EXPECT_EQ(table.metadata.at("averages"), "20");
  EXPECT_EQ(table.metadata_lines.at("averages"), 2);
}

TEST(CsvTest, BadCellsNameFileLineAndColumn) {
  auto parse = [](const std::string& text) { return [text] { ParseCsvTable(text, "ride.csv"); }; };
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,\n"), "ride.csv", 3, 2, "column 2 'a_g': empty cell");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,nan\n"), "ride.csv", 3, 2, "NaN");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,NaN\n"), "ride.csv", 3, 2, "NaN");
  ExpectCsvError(parse("time_s,a_g\n0,inf\n"), "ride.csv", 2, 2, "infinite");
  ExpectCsvError(parse("time_s,a_g\n0,1x\n"), "ride.csv", 2, 2, "'1x' is not a number");
  ExpectCsvError(parse("time_s,a_g\n0,1\n0.1,2,3\n"), "ride.csv", 3, 0,
                 "ragged row: 3 cells, the header (line 1) has 2");
  ExpectCsvError(parse("time_s,a_g\n0\n"), "ride.csv", 2, 0, "ragged row: 1 cells");
  ExpectCsvError(parse("time_s,,b_g\n"), "ride.csv", 1, 2, "empty column name");
  ExpectCsvError(parse("time_s,a_g,a_g\n"), "ride.csv", 1, 3, "duplicate column name");
  ExpectCsvError(parse("# only\n\n"), "ride.csv", 0, 0, "no header");
  ExpectCsvError(parse("# averages = 2\n# averages = 3\ntime_s\n"), "ride.csv", 2, 0,
                 "given twice");
}

TEST(CsvTest, MissingFileIsAUserError) {
  testing::ExpectCsvError([] { ReadCsvTable("/nonexistent/ride.csv"); }, "/nonexistent/ride.csv", 0,
                          0, "cannot open");
}

TEST(CsvTest, ConversionFactorChecksDimensions) {
  std::string error;
  const auto column = SplitColumnName("front_accel_g", &error);
  ASSERT_TRUE(column);
  const auto factor = ConversionFactor(*column, "in/s^2", &error);
  ASSERT_TRUE(factor) << error;
  EXPECT_NEAR(*factor, 386.08858, 1e-5);
  EXPECT_FALSE(ConversionFactor(*column, "in", &error));
  EXPECT_NE(error.find("wrong units"), std::string::npos) << error;
}

}  // namespace
}  // namespace railopt::signal
