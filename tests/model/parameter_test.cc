// Tests of src/model/parameter.*: lookups and the conversion to the internal
// system that the models' evaluations use.
#include <railopt/model/parameter.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <railopt/core/units.h>

namespace railopt {
namespace {

// A choice key's enum, its names in the order a schema lists them.
enum class Law { kPassive, kLocal, kModal };
constexpr EnumName<Law> kLawNames[] = {
    {Law::kPassive, "passive"}, {Law::kLocal, "local"}, {Law::kModal, "modal"}};
constexpr std::span<const EnumName<Law>> EnumNames(Law) { return kLawNames; }

// Another enum with a table of its own (read against the wrong key below).
enum class Side { kFront, kRear };
constexpr EnumName<Side> kSideNames[] = {{Side::kFront, "front"}, {Side::kRear, "rear"}};
constexpr std::span<const EnumName<Side>> EnumNames(Side) { return kSideNames; }

ParameterSchema Schema() {
  ParameterSchema s;
  s.Add(ParameterSpec::Real("control.cv", "lb-s/ft", 9000.0, "C_v", "velocity gain"));
  s.Add(ParameterSpec::Real("operation.speed_mph", "mph", 100.0, "v", "speed").Positive());
  s.Add(ParameterSpec::Real("track.scale", "", 1.0, "", "roughness factor"));
  s.Add(ParameterSpec::Real("odd.unit", "furlong/fortnight", 1.0, "", "a unit railopt lacks"));
  s.Add(ParameterSpec::Integer("track.class", 6, "", "FRA class"));
  s.Add(ParameterSpec::Choice("control.law", Law::kLocal, "the ride controller"));
  return s;
}

// Internal() must give exactly what converting the value at evaluation time
// gave (the models' results do not move by a bit), with the unit parsed once.
TEST(ParameterSetTest, InternalIsTheValueConvertedFromItsSchemaUnit) {
  const ParameterSchema schema = Schema();
  ParameterSet p(&schema);
  p.Set("control.cv", 12345.678, SourceLocation{"study.toml", 3});
  EXPECT_EQ(p.Internal("control.cv"), units::ToInternal(12345.678, "lb-s/ft"));
  EXPECT_EQ(p.Internal("operation.speed_mph"), units::ToInternal(100.0, "mph"));
  EXPECT_DOUBLE_EQ(p.Internal("operation.speed_mph"), 1760.0);  // 100 mph in in/s
  EXPECT_EQ(p.Internal("track.scale"), 1.0);                    // dimensionless
  p.Set("track.scale", std::int64_t{2}, SourceLocation{});      // an integer for a real
  EXPECT_EQ(p.Internal("track.scale"), 2.0);
  EXPECT_EQ(schema.Find("control.cv")->internal_factor, units::ToInternal(1.0, "lb-s/ft"));
}

TEST(ParameterSetTest, LookupsTakeStringViewsAndLiterals) {
  const ParameterSchema schema = Schema();
  const ParameterSet p(&schema);
  const std::string key = "control.cv";
  EXPECT_EQ(p.Real(std::string_view(key)), 9000.0);
  EXPECT_EQ(p.Real("control.cv"), 9000.0);
  EXPECT_EQ(p.Integer("track.class"), 6);
  EXPECT_EQ(schema.Find(std::string_view("track.scale"))->key, "track.scale");
  EXPECT_EQ(schema.Find("absent"), nullptr);
}

// A schema unit the parser does not know is a bug in the model, found when a
// model first asks for the converted value, not a silent factor of 1.
TEST(ParameterSetDeathTest, InternalOfAnUnknownUnitIsAnInternalError) {
  const ParameterSchema schema = Schema();
  const ParameterSet p(&schema);
  EXPECT_EQ(p.Real("odd.unit"), 1.0);
  EXPECT_DEATH(p.Internal("odd.unit"), "furlong/fortnight");
  EXPECT_DEATH(p.Internal("absent.key"), "undeclared parameter absent.key");
}

// The typed declaration lists the enum's names in its table's order, with the
// default's name; the read gives the enum back, whatever value was set.
TEST(ParameterSetTest, AChoiceKeyIsDeclaredAndReadAsItsEnum) {
  const ParameterSchema schema = Schema();
  const ParameterSpec& spec = *schema.Find("control.law");
  EXPECT_EQ(spec.kind, ParameterSpec::Kind::kChoice);
  EXPECT_EQ(spec.choices, (std::vector<std::string>{"passive", "local", "modal"}));
  EXPECT_EQ(std::get<std::string>(spec.default_value), "local");
  ParameterSet p(&schema);
  EXPECT_EQ(p.Choice<Law>("control.law"), Law::kLocal);
  p.Set("control.law", std::string("modal"), SourceLocation{"study.toml", 4});
  EXPECT_EQ(p.Choice<Law>("control.law"), Law::kModal);
  EXPECT_EQ(p.Choice("control.law"), "modal");
}

// A value outside the table is the user's error, naming the file, line, key
// and every allowed name, from the same table.
TEST(ParameterSetTest, ABadChoiceNamesTheKeyAndTheTablesNames) {
  const ParameterSchema schema = Schema();
  ParameterSet p(&schema);
  try {
    p.Set("control.law", std::string("modl"), SourceLocation{"study.toml", 7});
    FAIL() << "no UserError";
  } catch (const UserError& error) {
    EXPECT_EQ(error.key(), "control.law");
    EXPECT_EQ(error.where().line, 7);
    EXPECT_EQ(error.message(), "'modl' is not one of passive|local|modal");
  }
  EXPECT_EQ(p.Choice<Law>("control.law"), Law::kLocal);  // unchanged
}

// Reading a key as an enum whose names it was not declared with is a bug in
// the model, found on the first read whatever the value.
TEST(ParameterSetDeathTest, AChoiceReadAsAnotherEnumIsAnInternalError) {
  const ParameterSchema schema = Schema();
  const ParameterSet p(&schema);
  EXPECT_DEATH(p.Choice<Side>("control.law"), "control.law is not declared with the names");
  EXPECT_DEATH(p.Choice<Law>("track.class"), "track.class is not a choice");
}

TEST(EnumNamesTest, NamesAndValuesConvertBothWays) {
  EXPECT_STREQ(EnumToName(kLawNames, Law::kModal), "modal");
  EXPECT_EQ(EnumFromName(kLawNames, "passive"), Law::kPassive);
  EXPECT_EQ(EnumFromName(kLawNames, "Passive"), std::nullopt);  // names are exact
  EXPECT_EQ(EnumNameList(EnumNames(Side{})), (std::vector<std::string>{"front", "rear"}));
}

}  // namespace
}  // namespace railopt
