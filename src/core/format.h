// Numbers in messages and tables: the shortest "%g" text of a double with a
// given number of significant digits (6 by default: "0.1", "2.5e+06", "nan",
// "inf"), the same in every library that reports a value to the user.
#pragma once

#include <string>
#include <string_view>

namespace railopt {

// printf's "%.<digits>g" of value; digits in [1, 17] (clamped).
std::string FormatNumber(double value, int digits = 6);
// The same, with `missing` in place of a NaN or an infinity (a value that is
// not there: "n/a" in text reports, a dash in the HTML report).
std::string FormatNumber(double value, int digits, std::string_view missing);

}  // namespace railopt
