// Tests of src/model/parameter.*: lookups and the conversion to the internal
// system that the models' evaluations use.
#include <railopt/model/parameter.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>

#include <railopt/core/units.h>

namespace railopt {
namespace {

ParameterSchema Schema() {
  ParameterSchema s;
  s.Add(ParameterSpec::Real("control.cv", "lb-s/ft", 9000.0, "C_v", "velocity gain"));
  s.Add(ParameterSpec::Real("operation.speed_mph", "mph", 100.0, "v", "speed").Positive());
  s.Add(ParameterSpec::Real("track.scale", "", 1.0, "", "roughness factor"));
  s.Add(ParameterSpec::Real("odd.unit", "furlong/fortnight", 1.0, "", "a unit railopt lacks"));
  s.Add(ParameterSpec::Integer("track.class", 6, "", "FRA class"));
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

}  // namespace
}  // namespace railopt
