// Parameters of a model: the schema a model declares (ParameterSpec: key, unit,
// thesis symbol, valid range, default) and the resolved values of one
// evaluation (ParameterSet). Parameter *data* lives in study files under
// studies/; the code holds only the schema.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <railopt/core/enum_names.h>
#include <railopt/core/error.h>

namespace railopt {

// A parameter value as the user wrote it, after unit conversion to the key's unit.
using ParameterValue = std::variant<double, std::int64_t, bool, std::string>;

std::string ToString(const ParameterValue& value);

// One settable parameter of a model.
struct ParameterSpec {
  // kPath: a file name; relative paths are resolved against the study file that
  // wrote them (the runner does it), "" means none.
  enum class Kind { kReal, kInteger, kFlag, kChoice, kPath };

  std::string key;  // dotted path as in the study file: "actuator.kf"
  Kind kind = Kind::kReal;
  std::string unit;         // the key's unit (values are stored in it); "" = dimensionless
  std::string symbol;       // symbol in the thesis, e.g. "k_f"
  std::string description;  // one line, with the thesis equation or table
  ParameterValue default_value = 0.0;
  // Valid range of a real or integer parameter; an open bound excludes its value
  // (a mass must be > 0: lower = 0, lower_open = true).
  double lower = -1.0e300;
  double upper = 1.0e300;
  bool lower_open = false;
  bool upper_open = false;
  std::vector<std::string> choices;  // kChoice: the allowed strings
  // kReal: internal units (core/units.h) per `unit`, parsed once by
  // ParameterSchema::Add; NaN when units::Parse does not know `unit`.
  double internal_factor = 1.0;

  // Builders, so that a schema reads as a table.
  static ParameterSpec Real(std::string key, std::string unit, double default_value,
                            std::string symbol, std::string description);
  static ParameterSpec Integer(std::string key, std::int64_t default_value, std::string symbol,
                               std::string description);
  static ParameterSpec Flag(std::string key, bool default_value, std::string description);
  // A choice among the names of enum E, in its table's order (the top of this file).
  template <NamedEnum E>
  static ParameterSpec Choice(std::string key, E default_value, std::string description) {
    const auto names = EnumNames(default_value);
    return Choice(std::move(key), EnumNameList(names), EnumToName(names, default_value),
                  std::move(description));
  }
  // A choice among plain strings (a key not read as an enum).
  static ParameterSpec Choice(std::string key, std::vector<std::string> choices,
                              std::string default_value, std::string description);
  static ParameterSpec Path(std::string key, std::string description);
  ParameterSpec& Positive();                         // (0, inf): masses, volumes, time steps
  ParameterSpec& NonNegative();                      // [0, inf)
  ParameterSpec& Range(double lower, double upper);  // closed [lower, upper]
  ParameterSpec& OpenAbove(double lower);            // (lower, inf)

  // Empty when `value` is valid for this spec, else a message with the valid range.
  std::string Check(const ParameterValue& value) const;
  std::string RangeText() const;
};

// The ordered list of a model's parameters.
class ParameterSchema {
 public:
  ParameterSchema() = default;
  explicit ParameterSchema(std::vector<ParameterSpec> specs);

  void Add(ParameterSpec spec);
  // Lookup by a string_view: the evaluation path asks with literals, and no
  // temporary std::string (a heap block for keys over 15 characters) is built.
  const ParameterSpec* Find(std::string_view key) const;
  const std::vector<ParameterSpec>& specs() const { return specs_; }

 private:
  std::vector<ParameterSpec> specs_;
  std::map<std::string, size_t, std::less<>> index_;  // transparent: string_view lookup
};

// Values of every parameter of a schema for one evaluation: defaults first, then
// the study file, then overrides; each value remembers where it came from. A
// ParameterSet is a small value type: copy it to vary a design.
class ParameterSet {
 public:
  explicit ParameterSet(const ParameterSchema* schema);

  // Sets a value (already in the key's unit); throws UserError naming `where` and
  // the key for an unknown key, a wrong type, a non-finite number or a value out
  // of range. An integer is accepted for a real parameter.
  void Set(const std::string& key, const ParameterValue& value, const SourceLocation& where);

  double Real(std::string_view key) const;
  // Real(key) in the internal system: times the key's internal_factor (parsed
  // when the schema was built, so an evaluation parses no unit).
  double Internal(std::string_view key) const;
  std::int64_t Integer(std::string_view key) const;
  bool Flag(std::string_view key) const;
  // A choice key's value as its name (for messages and listings).
  const std::string& Choice(std::string_view key) const;
  // A choice key's value as the enum it was declared with (ParameterSpec::Choice<E>).
  // A key declared with other names is a bug, caught on its first read.
  template <NamedEnum E>
  E Choice(std::string_view key) const;
  const std::string& Path(std::string_view key) const;  // "" when not set
  const ParameterValue& Value(std::string_view key) const;
  // Where the value came from; empty file for a default.
  const SourceLocation& Source(std::string_view key) const;

  const ParameterSchema& schema() const { return *schema_; }

 private:
  size_t IndexOf(std::string_view key) const;
  const std::vector<std::string>& DeclaredChoices(std::string_view key) const;
  double RealAt(size_t index, std::string_view key) const;  // key: for the message only

  const ParameterSchema* schema_;
  std::vector<ParameterValue> values_;
  std::vector<SourceLocation> sources_;
};

template <NamedEnum E>
E ParameterSet::Choice(std::string_view key) const {
  const std::span<const EnumName<E>> names = EnumNames(E{});
  const std::vector<std::string>& declared = DeclaredChoices(key);
  bool same = declared.size() == names.size();
  for (size_t i = 0; same && i < names.size(); ++i) same = declared[i] == names[i].name;
  RAILOPT_CHECK(same,
                std::string(key) + " is not declared with the names of the enum it is read as");
  return *EnumFromName(names, Choice(key));
}

}  // namespace railopt
