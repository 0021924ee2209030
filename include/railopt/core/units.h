// Units. railopt computes in ONE internal system, the thesis' inch-pound-second
// system ("IPS"): length in, force lbf, time s, temperature degR; mass is then
// lbf-s^2/in (1 slug = 1/12 lbf-s^2/in), pressure psi (absolute), power in-lbf/s.
// Units are converted only at the edges: when a study file or --set gives a value,
// and when a metric is reported (the unit is part of every metric's name).
#pragma once

#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace railopt::units {

// Exponents of the four base dimensions of the internal system.
struct Dimension {
  int length = 0;
  int force = 0;
  int time = 0;
  int temperature = 0;
  bool operator==(const Dimension&) const = default;
  std::string ToString() const;
};

// A parsed unit: value_internal = value * factor.
struct Unit {
  double factor = 1.0;
  Dimension dimension;
};

// Parses a unit expression such as "lb-s^2/ft", "in^2/lbf", "ft^3/min", "psia",
// "in^2/s^2/degR" ("/" divides by the group that follows, "-" or "*" multiply).
// The empty string and "1" are dimensionless. Returns nullopt and sets *error
// for an unknown unit.
std::optional<Unit> Parse(std::string_view expression, std::string* error);

// Converts `value` given in unit `from` to unit `to`. Returns nullopt and sets
// *error when either unit is unknown or their dimensions differ.
std::optional<double> Convert(double value, std::string_view from, std::string_view to,
                              std::string* error);

// Converts between a named unit and the internal system. These are for units the
// code itself names (a literal such as "slug"); an unknown unit is a bug.
double ToInternal(double value, std::string_view unit);
double FromInternal(double value_internal, std::string_view unit);

// Constants of the internal system.
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;      // rad per cycle: w = kTwoPi f
inline constexpr double kStandardGravity = 9.80665 / 0.0254;  // in/s^2 (exactly 9.80665 m/s^2)
inline constexpr double kInchesPerFoot = 12.0;
inline constexpr double kInchesPerMeter = 1.0 / 0.0254;  // 1 in = 0.0254 m exactly
inline constexpr double kInPerSecPerMph = 17.6;          // 1 mph = 17.6 in/s
inline constexpr double kInLbfPerSecPerHp = 6600.0;      // 550 ft-lbf/s
inline constexpr double kInLbfPerSecPerKw = 8850.7458;   // 1 kW = 737.56 ft-lbf/s

}  // namespace railopt::units
