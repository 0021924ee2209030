#include "core/format.h"

#include <algorithm>
#include <cstdio>

namespace railopt {

std::string FormatNumber(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", std::clamp(digits, 1, 17), value);
  return buffer;
}

}  // namespace railopt
