#include <railopt/core/format.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace railopt {
namespace {

std::string Printf(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

TEST(FormatNumber, IsPrintfPercentGWithSixDigitsByDefault) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double value : {0.0, -0.0, 0.1, 1.0 / 3.0, 2.5e6, 123456.5, 1234567.0, -7.25e-12,
                             1e300, 5e-324, inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_EQ(FormatNumber(value), Printf("%.6g", value)) << value;
    EXPECT_EQ(FormatNumber(value, 4), Printf("%.4g", value)) << value;
    EXPECT_EQ(FormatNumber(value, 17), Printf("%.17g", value)) << value;
  }
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(2.5e6), "2.5e+06");
  EXPECT_EQ(FormatNumber(3.14159265, 3), "3.14");
  EXPECT_EQ(FormatNumber(3.14159265, 0), "3") << "digits clamped to [1, 17]";
  EXPECT_EQ(FormatNumber(0.1, 40), Printf("%.17g", 0.1));
}

TEST(ExactNumber, ReadsBackBitForBit) {
  const double values[] = {
      0.1,  1.0 / 3.0,           2.0 / 3.0 * 1e-300, 5e-324, 1.7976931348623157e308,
      -0.0, 123456789.123456789, 0.000123,           1e21,   6.02214076e23};
  for (const double value : values) {
    const std::string text = ExactNumber(value);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), value) << text;
    EXPECT_EQ(std::signbit(std::strtod(text.c_str(), nullptr)), std::signbit(value)) << text;
  }
  EXPECT_EQ(ExactNumber(0.1), "0.1");  // shortest, not %.17g's 0.10000000000000001
  EXPECT_EQ(ExactNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(ExactNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CsvField, QuotesAsRfc4180Says) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField(""), "");
}

}  // namespace
}  // namespace railopt
