#include "core/format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace railopt {

std::string FormatNumber(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", std::clamp(digits, 1, 17), value);
  return buffer;
}

std::string FormatNumber(double value, int digits, std::string_view missing) {
  return std::isfinite(value) ? FormatNumber(value, digits) : std::string(missing);
}

}  // namespace railopt
