#include <railopt/core/units.h>

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

#include <railopt/core/error.h>

namespace railopt::units {
namespace {

struct Atom {
  std::string_view name;
  double factor;  // to the internal system
  Dimension dimension;
};

constexpr Dimension kL{1, 0, 0, 0};
constexpr Dimension kF{0, 1, 0, 0};
constexpr Dimension kT{0, 0, 1, 0};
constexpr Dimension kTheta{0, 0, 0, 1};
constexpr Dimension kNone{0, 0, 0, 0};
constexpr Dimension kMass{-1, 1, 2, 0};      // lbf-s^2/in
constexpr Dimension kPressure{-2, 1, 0, 0};  // lbf/in^2
constexpr Dimension kPower{1, 1, -1, 0};     // in-lbf/s
constexpr Dimension kAccel{1, 0, -2, 0};
constexpr Dimension kFrequency{0, 0, -1, 0};

constexpr double kMetre = 39.37007874015748;        // in
constexpr double kNewton = 0.2248089430997105;      // lbf
constexpr double kSlug = 1.0 / 12.0;                // lbf-s^2/in
constexpr double kLbm = kSlug / 32.17404855643044;  // lbf-s^2/in

// Every unit railopt accepts. Force "lb" is the thesis' pound-force; mass in
// pounds must be written "lbm". Gauge pressure (psig) is deliberately absent:
// all pressures are absolute.
constexpr std::array kAtoms = {
    Atom{"in", 1.0, kL},
    Atom{"ft", 12.0, kL},
    Atom{"mi", 63360.0, kL},
    Atom{"m", kMetre, kL},
    Atom{"cm", kMetre / 100.0, kL},
    Atom{"mm", kMetre / 1000.0, kL},
    Atom{"km", kMetre * 1000.0, kL},
    Atom{"s", 1.0, kT},
    Atom{"sec", 1.0, kT},
    Atom{"ms", 1.0e-3, kT},
    Atom{"min", 60.0, kT},
    Atom{"h", 3600.0, kT},
    Atom{"hr", 3600.0, kT},
    Atom{"lbf", 1.0, kF},
    Atom{"lb", 1.0, kF},
    Atom{"kip", 1000.0, kF},
    Atom{"N", kNewton, kF},
    Atom{"kN", kNewton * 1000.0, kF},
    Atom{"slug", kSlug, kMass},
    Atom{"lbm", kLbm, kMass},
    Atom{"kg", kNewton / kMetre, kMass},
    Atom{"t", 1000.0 * kNewton / kMetre, kMass},
    Atom{"psi", 1.0, kPressure},
    Atom{"psia", 1.0, kPressure},
    Atom{"Pa", kNewton / (kMetre * kMetre), kPressure},
    Atom{"kPa", 1.0e3 * kNewton / (kMetre * kMetre), kPressure},
    Atom{"MPa", 1.0e6 * kNewton / (kMetre * kMetre), kPressure},
    Atom{"bar", 1.0e5 * kNewton / (kMetre * kMetre), kPressure},
    Atom{"degR", 1.0, kTheta},
    Atom{"R", 1.0, kTheta},
    Atom{"K", 1.8, kTheta},
    Atom{"hp", kInLbfPerSecPerHp, kPower},
    Atom{"W", kInLbfPerSecPerKw / 1000.0, kPower},
    Atom{"kW", kInLbfPerSecPerKw, kPower},
    Atom{"g", kStandardGravity, kAccel},
    Atom{"Hz", 1.0, kFrequency},
    Atom{"rad", 1.0, kNone},
    Atom{"mph", kInPerSecPerMph, Dimension{1, 0, -1, 0}},
    Atom{"1", 1.0, kNone},
    Atom{"%", 0.01, kNone},
};

Dimension Scaled(Dimension d, int power) {
  return {d.length * power, d.force * power, d.time * power, d.temperature * power};
}
Dimension Add(Dimension a, Dimension b) {
  return {a.length + b.length, a.force + b.force, a.time + b.time, a.temperature + b.temperature};
}

// Exponents are bounded so that a unit's dimension stays a small int: a
// written exponent to +-kMaxExponent, each accumulated one to +-kMaxDimension
// (no physical unit comes near either).
constexpr int kMaxExponent = 99;
constexpr int kMaxDimension = 999;
bool InRange(Dimension d) {
  for (int power : {d.length, d.force, d.time, d.temperature}) {
    if (power > kMaxDimension || power < -kMaxDimension) return false;
  }
  return true;
}

}  // namespace

std::string Dimension::ToString() const {
  std::string out;
  auto part = [&out](const char* symbol, int power) {
    if (power == 0) return;
    if (!out.empty()) out += " ";
    out += symbol;
    if (power != 1) {
      out += '^';
      out += std::to_string(power);
    }
  };
  part("length", length);
  part("force", force);
  part("time", time);
  part("temperature", temperature);
  return out.empty() ? "dimensionless" : out;
}

std::optional<Unit> Parse(std::string_view expression, std::string* error) {
  Unit result;
  bool denominator = false;
  size_t i = 0;
  const size_t n = expression.size();
  auto skip_spaces = [&] {
    while (i < n && expression[i] == ' ') ++i;
  };
  skip_spaces();
  if (i == n) return result;
  while (i < n) {
    skip_spaces();
    size_t start = i;
    while (i < n && (std::isalpha(static_cast<unsigned char>(expression[i])) ||
                     expression[i] == '%' || (i == start && expression[i] == '1'))) {
      ++i;
    }
    const std::string_view name = expression.substr(start, i - start);
    int power = 1;
    if (i < n && expression[i] == '^') {
      ++i;
      size_t digits = i;
      if (i < n && expression[i] == '-') ++i;
      while (i < n && std::isdigit(static_cast<unsigned char>(expression[i]))) ++i;
      const std::string_view digits_text = expression.substr(digits, i - digits);
      const auto parsed =
          std::from_chars(digits_text.data(), digits_text.data() + digits_text.size(), power);
      if (digits == i || parsed.ec != std::errc() ||
          parsed.ptr != digits_text.data() + digits_text.size()) {
        if (error) *error = "bad exponent in unit '" + std::string(expression) + "'";
        return std::nullopt;
      }
      if (power > kMaxExponent || power < -kMaxExponent) {
        if (error) {
          *error = "exponent out of range (at most " + std::to_string(kMaxExponent) +
                   " either way) in unit '" + std::string(expression) + "'";
        }
        return std::nullopt;
      }
    }
    const Atom* atom = nullptr;
    for (const Atom& candidate : kAtoms) {
      if (candidate.name == name) atom = &candidate;
    }
    if (atom == nullptr) {
      if (error) {
        *error = "unknown unit '" + std::string(name) + "' in '" + std::string(expression) + "'";
      }
      return std::nullopt;
    }
    const int signed_power = denominator ? -power : power;
    result.factor *= std::pow(atom->factor, signed_power);
    result.dimension = Add(result.dimension, Scaled(atom->dimension, signed_power));
    if (!InRange(result.dimension)) {
      if (error) *error = "exponents out of range in unit '" + std::string(expression) + "'";
      return std::nullopt;
    }
    skip_spaces();
    if (i == n) break;
    const char separator = expression[i++];
    if (separator == '/') {
      denominator = true;
    } else if (separator != '-' && separator != '*' && separator != '.') {
      if (error) {
        *error = "unexpected '" + std::string(1, separator) + "' in unit '" +
                 std::string(expression) + "'";
      }
      return std::nullopt;
    }
  }
  return result;
}

std::optional<double> Convert(double value, std::string_view from, std::string_view to,
                              std::string* error) {
  const auto source = Parse(from, error);
  if (!source) return std::nullopt;
  const auto target = Parse(to, error);
  if (!target) return std::nullopt;
  if (!(source->dimension == target->dimension)) {
    if (error) {
      *error = "unit '" + std::string(from) + "' (" + source->dimension.ToString() +
               ") cannot be converted to '" + std::string(to) + "' (" +
               target->dimension.ToString() + ")";
    }
    return std::nullopt;
  }
  return value * source->factor / target->factor;
}

double ToInternal(double value, std::string_view unit) {
  std::string error;
  const auto parsed = Parse(unit, &error);
  RAILOPT_CHECK(parsed.has_value(), error);
  return value * parsed->factor;
}

double FromInternal(double value_internal, std::string_view unit) {
  std::string error;
  const auto parsed = Parse(unit, &error);
  RAILOPT_CHECK(parsed.has_value(), error);
  return value_internal / parsed->factor;
}

}  // namespace railopt::units
