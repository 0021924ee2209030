#include "core/format.h"

#include <gtest/gtest.h>

#include <cstdio>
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

}  // namespace
}  // namespace railopt
