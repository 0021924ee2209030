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
// A number in a text report: `digits` significant digits, "n/a" when not finite.
std::string ReportNumber(double value, int digits = 4);

// The shortest text that reads back as exactly `value` (std::to_chars):
// "0.1", "1e+300", "5e-324"; "nan", "inf", "-inf" for the non-finite. For
// machine-read output (CSV) where a value must round-trip bit for bit.
std::string ExactNumber(double value);

// One CSV field as RFC 4180 writes it: quoted when it holds a comma, a quote,
// a CR or an LF, with each quote doubled; as it is otherwise.
std::string CsvField(std::string_view text);

}  // namespace railopt
