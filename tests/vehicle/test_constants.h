// Constants the vehicle tests share: defined once, since a unity build
// compiles several test files as one translation unit.
#pragma once

#include <railopt/core/error.h>
#include <railopt/core/units.h>

namespace railopt::vehicle {

inline constexpr double kMph = units::kInPerSecPerMph;  // in/s per mph
inline const SourceLocation kHere{"<test>", 1};         // where a test's Set() calls come from

}  // namespace railopt::vehicle
