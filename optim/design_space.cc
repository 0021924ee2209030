#include <railopt/optim/design_space.h>

#include <cmath>
#include <numeric>
#include <random>

namespace railopt::optim {
namespace {

double Unit01(std::mt19937_64& generator) {
  // 53 random bits -> [0, 1); independent of the standard library's distributions.
  return static_cast<double>(generator() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

double Variable::FromUnit(double u) const {
  if (scale == Scale::kValue) return u;
  if (scale == Scale::kLog) return lower * std::pow(upper / lower, u);
  return lower + u * (upper - lower);
}

double Variable::ToUnit(double value) const {
  if (scale == Scale::kValue) return value;
  if (scale == Scale::kLog) return std::log(value / lower) / std::log(upper / lower);
  return (value - lower) / (upper - lower);
}

DesignSpace::DesignSpace(std::vector<Variable> variables) : variables_(std::move(variables)) {}

void DesignSpace::Validate(const ParameterSchema& schema) const {
  if (variables_.empty()) throw UserError("a study needs at least one [[variables]] entry");
  for (size_t i = 0; i < variables_.size(); ++i) {
    const Variable& v = variables_[i];
    for (size_t j = 0; j < i; ++j) {
      if (variables_[j].key == v.key) throw UserError(v.where, v.key, "variable declared twice");
    }
    const ParameterSpec* spec = schema.Find(v.key);
    if (spec == nullptr) throw UserError(v.where, v.key, "unknown key (see `railopt keys`)");
    if (spec->kind != ParameterSpec::Kind::kReal) {
      throw UserError(v.where, v.key, "a design variable must be a real parameter");
    }
    if (!(v.lower < v.upper)) {
      throw UserError(v.where, v.key, "lower bound must be below upper bound");
    }
    if (v.scale == Variable::Scale::kLog && v.lower <= 0.0) {
      throw UserError(v.where, v.key, "scale = \"log\" needs lower > 0");
    }
    for (double bound : {v.lower, v.upper}) {
      if (v.scale == Variable::Scale::kValue) continue;  // checked by what samples it
      const std::string problem = spec->Check(bound);
      if (!problem.empty()) throw UserError(v.where, v.key, "bound " + problem);
    }
  }
}

std::vector<double> DesignSpace::FromUnit(const std::vector<double>& u) const {
  std::vector<double> values(u.size());
  for (size_t i = 0; i < u.size(); ++i) values[i] = variables_[i].FromUnit(u[i]);
  return values;
}

std::vector<double> DesignSpace::ToUnit(const std::vector<double>& values) const {
  std::vector<double> u(values.size());
  for (size_t i = 0; i < values.size(); ++i) u[i] = variables_[i].ToUnit(values[i]);
  return u;
}

std::vector<std::vector<double>> UniformSamples(size_t count, size_t dimension,
                                                std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  for (auto& point : points) {
    for (auto& x : point) x = Unit01(generator);
  }
  return points;
}

std::vector<std::vector<double>> LatinHypercube(size_t count, size_t dimension,
                                                std::uint64_t seed) {
  std::mt19937_64 generator(seed);
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  std::vector<size_t> strata(count);
  for (size_t d = 0; d < dimension; ++d) {
    std::iota(strata.begin(), strata.end(), size_t{0});
    for (size_t i = count; i > 1; --i) {  // Fisher-Yates with our own draws
      const size_t j = static_cast<size_t>(Unit01(generator) * static_cast<double>(i));
      std::swap(strata[i - 1], strata[std::min(j, i - 1)]);
    }
    for (size_t i = 0; i < count; ++i) {
      points[i][d] =
          (static_cast<double>(strata[i]) + Unit01(generator)) / static_cast<double>(count);
    }
  }
  return points;
}

std::vector<std::vector<double>> Grid(const std::vector<size_t>& levels) {
  size_t total = 1;
  for (size_t l : levels) total *= l;
  std::vector<std::vector<double>> points(total, std::vector<double>(levels.size()));
  for (size_t index = 0; index < total; ++index) {
    size_t rest = index;
    for (size_t d = 0; d < levels.size(); ++d) {
      const size_t level = rest % levels[d];
      rest /= levels[d];
      points[index][d] = static_cast<double>(level) / static_cast<double>(levels[d] - 1);
    }
  }
  return points;
}

}  // namespace railopt::optim
