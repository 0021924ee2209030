// Numbers in messages and tables: the shortest "%g" text of a double with a
// given number of significant digits (6 by default: "0.1", "2.5e+06", "nan",
// "inf"), the same in every library that reports a value to the user.
#pragma once

#include <string>

namespace railopt {

// printf's "%.<digits>g" of value; digits in [1, 17] (clamped).
std::string FormatNumber(double value, int digits = 6);

}  // namespace railopt
