// Design variables: model keys with bounds and a scale. Algorithms see the unit
// box [0, 1]^n; a variable maps u in [0, 1] to its value linearly
// (lower + u (upper - lower)) or logarithmically (lower (upper/lower)^u).
// A kValue variable's coordinate is its value itself: the samples of an
// uncertain input (the sensitivity study), whose bounds are its distribution's
// support and may be infinite.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <railopt/core/error.h>
#include <railopt/model/parameter.h>

namespace railopt::optim {

struct Variable {
  std::string key;  // a real parameter of the model: "control.cv"
  double lower = 0.0;
  double upper = 1.0;
  enum class Scale { kLinear, kLog, kValue } scale = Scale::kLinear;
  SourceLocation where;  // where it was declared, for errors

  double FromUnit(double u) const;
  double ToUnit(double value) const;
};

class DesignSpace {
 public:
  DesignSpace() = default;
  explicit DesignSpace(std::vector<Variable> variables);

  // Checks every variable against the model's schema before any evaluation:
  // unknown key, non-real key, lower >= upper, log scale with lower <= 0, and
  // bounds outside the key's valid range (not for a kValue variable, whose
  // sampler checks its values). Throws UserError naming the variable.
  void Validate(const ParameterSchema& schema) const;

  size_t size() const { return variables_.size(); }
  const std::vector<Variable>& variables() const { return variables_; }
  std::vector<double> FromUnit(const std::vector<double>& u) const;
  std::vector<double> ToUnit(const std::vector<double>& values) const;

 private:
  std::vector<Variable> variables_;
};

// Seeded sampling in the unit box. The generator is std::mt19937_64 with our own
// conversion to [0, 1), so a seed gives the same points on every platform.
std::vector<std::vector<double>> UniformSamples(size_t count, size_t dimension, std::uint64_t seed);
// Latin hypercube: each variable's range cut into `count` strata, one point per stratum.
std::vector<std::vector<double>> LatinHypercube(size_t count, size_t dimension, std::uint64_t seed);
// Full factorial grid with `levels` points per variable (levels >= 2), unit box.
std::vector<std::vector<double>> Grid(const std::vector<size_t>& levels);

}  // namespace railopt::optim
