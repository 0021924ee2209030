#include "design_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include <railopt/optim/design_space.h>

namespace railopt::robustness {
namespace {

// ParameterSpec's "no bound" is +-1e300 (ParameterSpec::RangeText).
bool Unbounded(double bound) { return std::abs(bound) > 1.0e299; }

// Share of a closed-at-zero or signed key's designs at exactly 0: zero gains,
// dampers and volumes are valid and are the edge most likely to divide by 0.
constexpr double kZeroShare = 0.05;

double Uniform01(std::mt19937_64* generator) {
  // 53 random bits, as optim's samplers draw them (same points on every platform).
  return static_cast<double>((*generator)() >> 11) * 0x1.0p-53;
}

// The value at `u` moved inside the open bounds and kept in the closed ones.
double Inside(const ParameterSpec& spec, double value) {
  const double inf = std::numeric_limits<double>::infinity();
  if (value <= spec.lower)
    value = spec.lower_open ? std::nextafter(spec.lower, inf) : std::max(value, spec.lower);
  if (value >= spec.upper)
    value = spec.upper_open ? std::nextafter(spec.upper, -inf) : std::min(value, spec.upper);
  return value;
}

ParameterValue IntegerAt(const ParameterSpec& spec, const KeySpan& span, double u) {
  double value = 0.0;
  if (span.scale == KeySpan::Scale::kLog) {
    value = std::round(span.At(u));
  } else {
    // Every integer of [lower, upper] an equal share of the interval.
    value = std::floor(span.lower + u * (span.upper - span.lower + 1.0));
  }
  value = std::clamp(value, std::ceil(std::max(span.lower, spec.lower)),
                     std::floor(std::min(span.upper, spec.upper)));
  return static_cast<std::int64_t>(value);
}

std::string ValueText(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) {
    std::ostringstream out;
    out.precision(17);  // round-trips: the re-run is the same design
    out << *real;
    return out.str();
  }
  return railopt::ToString(value);
}

}  // namespace

double KeySpan::At(double u) const {
  if (u < zero_share) return 0.0;
  const double v = zero_share > 0.0 ? (u - zero_share) / (1.0 - zero_share) : u;
  switch (scale) {
    case Scale::kLinear:
      return lower + v * (upper - lower);
    case Scale::kLog:
      return lower * std::pow(upper / lower, v);
    case Scale::kSignedLog:
      // -upper .. -lower for v < 1/2, then lower .. upper: monotone in v.
      if (v < 0.5) return -lower * std::pow(upper / lower, 1.0 - 2.0 * v);
      return lower * std::pow(upper / lower, 2.0 * v - 1.0);
  }
  return lower;
}

KeySpan SpanOf(const ParameterSpec& spec, const SamplerOptions& options) {
  KeySpan span;
  if (const auto it = options.cost_bounds.find(spec.key); it != options.cost_bounds.end()) {
    span.scale = it->second.log ? KeySpan::Scale::kLog : KeySpan::Scale::kLinear;
    span.lower = it->second.lower;
    span.upper = it->second.upper;
    return span;
  }
  double reference = 1.0;
  if (const auto* d = std::get_if<double>(&spec.default_value); d && *d != 0.0)
    reference = std::abs(*d);
  if (const auto* i = std::get_if<std::int64_t>(&spec.default_value); i && *i != 0)
    reference = std::abs(static_cast<double>(*i));
  const double widen = std::pow(10.0, options.envelope_decades);
  const bool has_lower = !Unbounded(spec.lower), has_upper = !Unbounded(spec.upper);
  if (has_lower && has_upper) {
    // A finite range: all of it; log where it is positive and spans decades.
    const bool log = spec.lower > 0.0 && spec.upper / spec.lower >= 100.0;
    span.scale = log ? KeySpan::Scale::kLog : KeySpan::Scale::kLinear;
    span.lower = spec.lower;
    span.upper = spec.upper;
  } else if (has_lower && spec.lower >= 0.0) {
    // (lower, inf) or [0, inf): log over the envelope, cut at the bound.
    span.scale = KeySpan::Scale::kLog;
    span.lower = std::max(spec.lower, reference / widen);
    span.upper = reference * widen;
    if (span.lower == 0.0) span.lower = reference / widen;
    if (spec.lower == 0.0 && !spec.lower_open) span.zero_share = kZeroShare;
  } else if (has_lower) {
    span.lower = spec.lower;
    span.upper = reference * widen;
  } else if (has_upper) {
    span.lower = -reference * widen;
    span.upper = spec.upper;
  } else {
    span.scale = KeySpan::Scale::kSignedLog;
    span.lower = reference / widen;
    span.upper = reference * widen;
    span.zero_share = kZeroShare;
  }
  return span;
}

std::vector<Design> SampleDesigns(const ParameterSchema& schema, size_t count,
                                  const SamplerOptions& options) {
  std::vector<const ParameterSpec*> numeric;
  for (const ParameterSpec& spec : schema.specs())
    if (spec.kind == ParameterSpec::Kind::kReal || spec.kind == ParameterSpec::Kind::kInteger)
      numeric.push_back(&spec);
  const auto cube = optim::LatinHypercube(count, numeric.size(), options.seed);
  // Choices and flags: their own stream, so adding a numeric key leaves them be.
  std::mt19937_64 generator(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<Design> designs(count);
  for (size_t n = 0; n < count; ++n) {
    size_t dimension = 0;
    for (const ParameterSpec& spec : schema.specs()) {
      ParameterValue value;
      switch (spec.kind) {
        case ParameterSpec::Kind::kReal:
          value = Inside(spec, SpanOf(spec, options).At(cube[n][dimension++]));
          break;
        case ParameterSpec::Kind::kInteger:
          value = IntegerAt(spec, SpanOf(spec, options), cube[n][dimension++]);
          break;
        case ParameterSpec::Kind::kFlag:
          value = Uniform01(&generator) < 0.5;
          break;
        case ParameterSpec::Kind::kChoice: {
          const double k = Uniform01(&generator) * static_cast<double>(spec.choices.size());
          value = spec.choices[std::min(static_cast<size_t>(k), spec.choices.size() - 1)];
          if (const auto it = options.fixed_choices.find(spec.key);
              it != options.fixed_choices.end())
            value = it->second;
          break;
        }
        case ParameterSpec::Kind::kPath: {
          const auto it = options.paths.find(spec.key);
          if (it == options.paths.end()) continue;  // the study's value (none)
          value = it->second;
          break;
        }
      }
      designs[n].emplace_back(spec.key, std::move(value));
    }
  }
  return designs;
}

std::string SetArguments(const Design& design) {
  std::string text;
  for (const auto& [key, value] : design) {
    if (!text.empty()) text += ' ';
    text += "--set " + key + "=" + ValueText(value);
  }
  return text;
}

}  // namespace railopt::robustness
