#include <railopt/model/parameter.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <railopt/core/units.h>

namespace railopt {

std::string ToString(const ParameterValue& value) {
  if (const auto* real = std::get_if<double>(&value)) {
    std::ostringstream out;
    out.precision(10);
    out << *real;
    return out.str();
  }
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return std::to_string(*integer);
  if (const auto* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  return std::get<std::string>(value);
}

ParameterSpec ParameterSpec::Real(std::string key, std::string unit, double default_value,
                                  std::string symbol, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = Kind::kReal;
  spec.unit = std::move(unit);
  spec.default_value = default_value;
  spec.symbol = std::move(symbol);
  spec.description = std::move(description);
  return spec;
}

ParameterSpec ParameterSpec::Integer(std::string key, std::int64_t default_value,
                                     std::string symbol, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = Kind::kInteger;
  spec.default_value = default_value;
  spec.symbol = std::move(symbol);
  spec.description = std::move(description);
  return spec;
}

ParameterSpec ParameterSpec::Flag(std::string key, bool default_value, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = Kind::kFlag;
  spec.default_value = default_value;
  spec.description = std::move(description);
  return spec;
}

ParameterSpec ParameterSpec::Choice(std::string key, std::vector<std::string> choices,
                                    std::string default_value, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = Kind::kChoice;
  spec.choices = std::move(choices);
  spec.default_value = std::move(default_value);
  spec.description = std::move(description);
  return spec;
}

ParameterSpec ParameterSpec::Path(std::string key, std::string description) {
  ParameterSpec spec;
  spec.key = std::move(key);
  spec.kind = Kind::kPath;
  spec.default_value = std::string();
  spec.description = std::move(description);
  return spec;
}

ParameterSpec& ParameterSpec::Positive() {
  lower = 0.0;
  lower_open = true;
  return *this;
}

ParameterSpec& ParameterSpec::NonNegative() {
  lower = 0.0;
  lower_open = false;
  return *this;
}

ParameterSpec& ParameterSpec::Range(double lo, double hi) {
  lower = lo;
  upper = hi;
  lower_open = false;
  upper_open = false;
  return *this;
}

ParameterSpec& ParameterSpec::OpenAbove(double lo) {
  lower = lo;
  lower_open = true;
  return *this;
}

std::string ParameterSpec::RangeText() const {
  switch (kind) {
    case Kind::kFlag:
      return "true or false";
    case Kind::kPath:
      return "a file path";
    case Kind::kChoice: {
      std::string text;
      for (const auto& choice : choices) text += (text.empty() ? "" : "|") + choice;
      return text;
    }
    case Kind::kReal:
    case Kind::kInteger:
      break;
  }
  auto number = [](double v) {
    std::ostringstream out;
    out << v;
    return out.str();
  };
  const bool has_lower = lower > -1.0e299;
  const bool has_upper = upper < 1.0e299;
  std::string text = kind == Kind::kInteger ? "an integer" : "a number";
  if (has_lower && has_upper) {
    text += std::string(" in ") + (lower_open ? "(" : "[") + number(lower) + ", " + number(upper) +
            (upper_open ? ")" : "]");
  } else if (has_lower) {
    text += (lower_open ? " > " : " >= ") + number(lower);
  } else if (has_upper) {
    text += (upper_open ? " < " : " <= ") + number(upper);
  }
  if (!unit.empty()) text += " " + unit;
  return text;
}

std::string ParameterSpec::Check(const ParameterValue& value) const {
  switch (kind) {
    case Kind::kFlag:
      if (!std::holds_alternative<bool>(value)) return "expected true or false";
      return "";
    case Kind::kPath:
      if (!std::holds_alternative<std::string>(value)) return "expected a file path string";
      return "";
    case Kind::kChoice: {
      const auto* text = std::get_if<std::string>(&value);
      if (text == nullptr) return "expected one of " + RangeText();
      for (const auto& choice : choices) {
        if (choice == *text) return "";
      }
      return "'" + *text + "' is not one of " + RangeText();
    }
    case Kind::kInteger:
    case Kind::kReal:
      break;
  }
  double number = 0.0;
  if (const auto* real = std::get_if<double>(&value)) {
    if (kind == Kind::kInteger) return "expected an integer, got " + ToString(value);
    number = *real;
  } else if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    number = static_cast<double>(*integer);
  } else {
    return "expected " + RangeText() + ", got " + ToString(value);
  }
  if (!std::isfinite(number)) return "value must be finite, got " + ToString(value);
  const bool below = lower_open ? number <= lower : number < lower;
  const bool above = upper_open ? number >= upper : number > upper;
  if (below || above) return ToString(value) + " is out of range: expected " + RangeText();
  return "";
}

ParameterSchema::ParameterSchema(std::vector<ParameterSpec> specs) {
  for (auto& spec : specs) Add(std::move(spec));
}

void ParameterSchema::Add(ParameterSpec spec) {
  RAILOPT_CHECK(index_.count(spec.key) == 0, "duplicate parameter key " + spec.key);
  RAILOPT_CHECK(spec.Check(spec.default_value).empty(),
                "default of " + spec.key + " invalid: " + spec.Check(spec.default_value));
  if (spec.kind == ParameterSpec::Kind::kReal && !spec.unit.empty()) {
    std::string error;
    const auto unit = units::Parse(spec.unit, &error);
    spec.internal_factor = unit ? unit->factor : std::numeric_limits<double>::quiet_NaN();
  }
  index_[spec.key] = specs_.size();
  specs_.push_back(std::move(spec));
}

const ParameterSpec* ParameterSchema::Find(std::string_view key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

ParameterSet::ParameterSet(const ParameterSchema* schema) : schema_(schema) {
  RAILOPT_CHECK(schema != nullptr, "ParameterSet needs a schema");
  values_.reserve(schema->specs().size());
  for (const auto& spec : schema->specs()) values_.push_back(spec.default_value);
  sources_.resize(values_.size());
}

size_t ParameterSet::IndexOf(std::string_view key) const {
  const ParameterSpec* spec = schema_->Find(key);
  RAILOPT_CHECK(spec != nullptr, "model asked for undeclared parameter " + std::string(key));
  return static_cast<size_t>(spec - schema_->specs().data());
}

void ParameterSet::Set(const std::string& key, const ParameterValue& value,
                       const SourceLocation& where) {
  const ParameterSpec* spec = schema_->Find(key);
  if (spec == nullptr) throw UserError(where, key, "unknown key (see `railopt keys`)");
  const std::string problem = spec->Check(value);
  if (!problem.empty()) throw UserError(where, key, problem);
  const size_t index = static_cast<size_t>(spec - schema_->specs().data());
  if (spec->kind == ParameterSpec::Kind::kReal) {
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      values_[index] = static_cast<double>(*integer);
      sources_[index] = where;
      return;
    }
  }
  values_[index] = value;
  sources_[index] = where;
}

double ParameterSet::Real(std::string_view key) const { return RealAt(IndexOf(key), key); }

double ParameterSet::RealAt(size_t index, std::string_view key) const {
  const auto& value = values_[index];
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    return static_cast<double>(*integer);
  }
  RAILOPT_CHECK(std::holds_alternative<double>(value),
                std::string(key) + " is not a real parameter");
  return std::get<double>(value);
}

double ParameterSet::Internal(std::string_view key) const {
  const size_t index = IndexOf(key);
  const ParameterSpec& spec = schema_->specs()[index];
  RAILOPT_CHECK(std::isfinite(spec.internal_factor),
                std::string(key) + ": unit '" + spec.unit + "' has no internal conversion");
  return RealAt(index, key) * spec.internal_factor;
}

std::int64_t ParameterSet::Integer(std::string_view key) const {
  const auto& value = values_[IndexOf(key)];
  RAILOPT_CHECK(std::holds_alternative<std::int64_t>(value),
                std::string(key) + " is not an integer parameter");
  return std::get<std::int64_t>(value);
}

bool ParameterSet::Flag(std::string_view key) const {
  const auto& value = values_[IndexOf(key)];
  RAILOPT_CHECK(std::holds_alternative<bool>(value), std::string(key) + " is not a flag");
  return std::get<bool>(value);
}

const std::string& ParameterSet::Choice(std::string_view key) const {
  const auto& value = values_[IndexOf(key)];
  RAILOPT_CHECK(std::holds_alternative<std::string>(value), std::string(key) + " is not a choice");
  return std::get<std::string>(value);
}

const std::vector<std::string>& ParameterSet::DeclaredChoices(std::string_view key) const {
  const ParameterSpec& spec = schema_->specs()[IndexOf(key)];
  RAILOPT_CHECK(spec.kind == ParameterSpec::Kind::kChoice, std::string(key) + " is not a choice");
  return spec.choices;
}

const std::string& ParameterSet::Path(std::string_view key) const {
  const auto& value = values_[IndexOf(key)];
  RAILOPT_CHECK(std::holds_alternative<std::string>(value), std::string(key) + " is not a path");
  return std::get<std::string>(value);
}

const ParameterValue& ParameterSet::Value(std::string_view key) const {
  return values_[IndexOf(key)];
}

const SourceLocation& ParameterSet::Source(std::string_view key) const {
  return sources_[IndexOf(key)];
}

}  // namespace railopt
