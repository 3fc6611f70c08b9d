// What cdik-param prints and reads: values must survive the round trip, keep their type, and be valid YAML.
#include <gtest/gtest.h>

#include <cmath>

#include "cdik/parameters/parameter_declaration.hpp"
#include "cdik/parameters/value_text.hpp"
#include "cdik/parameters/wire_conversion.hpp"

namespace cdik::parameters {
namespace {

TEST(FormatValue, KeepsTheTypeVisible) {
  EXPECT_EQ(formatValue(1.0), "1.0");
  EXPECT_EQ(formatValue(0.015), "0.015");
  EXPECT_EQ(formatValue(1e-10), "1e-10");
  EXPECT_EQ(formatValue(std::int64_t{100}), "100");
  EXPECT_EQ(formatValue(true), "true");
  EXPECT_EQ(formatValue(std::string("a \"b\"")), "\"a \\\"b\\\"\"");
  EXPECT_EQ((formatValue(std::vector<std::string>{"ur10e", "ur5"})), "[\"ur10e\", \"ur5\"]");
  EXPECT_EQ((formatValue(std::vector<double>{1.0, 0.5})), "[1.0, 0.5]");
}

TEST(FormatRange, UsesIntervalNotation) {
  EXPECT_EQ(formatRange({0.0, 0.5, false, false}), "[0, 0.5]");
  EXPECT_EQ(formatRange({0.0, 2.0, true, false}), "(0, 2]");
}

TEST(ParseValueAs, ReadsTheDeclaredType) {
  EXPECT_EQ(parseValueAs("1", ParameterType::kDouble), ParameterValue{1.0});
  EXPECT_EQ(parseValueAs("0.015", ParameterType::kDouble), ParameterValue{0.015});
  EXPECT_TRUE(std::isnan(std::get<double>(*parseValueAs("nan", ParameterType::kDouble))));
  EXPECT_EQ(parseValueAs("42", ParameterType::kInteger), ParameterValue{std::int64_t{42}});
  EXPECT_FALSE(parseValueAs("4.5", ParameterType::kInteger));
  EXPECT_FALSE(parseValueAs("abc", ParameterType::kDouble));
  EXPECT_EQ(parseValueAs("true", ParameterType::kBool), ParameterValue{true});
  const std::vector<std::string> strings = {"a", "b c"};
  EXPECT_EQ(parseValueAs("[a, \"b c\"]", ParameterType::kStringArray), ParameterValue{strings});
}

TEST(ParseValueGuessingType, ActsLikeYaml) {
  EXPECT_EQ(typeOf(parseValueGuessingType("3")), ParameterType::kInteger);
  EXPECT_EQ(typeOf(parseValueGuessingType("3.0")), ParameterType::kDouble);
  EXPECT_EQ(typeOf(parseValueGuessingType("false")), ParameterType::kBool);
  EXPECT_EQ(typeOf(parseValueGuessingType("ur10e")), ParameterType::kString);
  EXPECT_EQ(typeOf(parseValueGuessingType("[1, 2]")), ParameterType::kIntegerArray);
  EXPECT_EQ(typeOf(parseValueGuessingType("[x, y]")), ParameterType::kStringArray);
}

TEST(WireConversion, RoundTripsEveryType) {
  const std::vector<ParameterValue> values = {ParameterValue{},
                                              true,
                                              std::int64_t{-7},
                                              0.25,
                                              std::string("text"),
                                              std::vector<std::uint8_t>{1, 255},
                                              std::vector<bool>{true, false},
                                              std::vector<std::int64_t>{1, 2},
                                              std::vector<double>{0.5},
                                              std::vector<std::string>{"a"}};
  for (const ParameterValue& value : values) {
    const auto wire = toWire(value);
    EXPECT_EQ(wire.type(), value.index());
    EXPECT_EQ(fromWire(wire), value) << formatValue(value);
  }
  rcl_interfaces::msg::dds_::ParameterValue_ bad;
  bad.type(42);
  EXPECT_FALSE(fromWire(bad));
}

TEST(WireConversion, DescriptorCarriesRangeUnitAndReadOnly) {
  ParameterDeclaration horizon;
  horizon.name = "horizon";
  horizon.type = ParameterType::kDouble;
  horizon.default_value = 0.2;
  horizon.unit = "s";
  horizon.range = NumericRange{0.0, 2.0, true, false};
  horizon.description = "prediction horizon";
  const auto descriptor = toDescriptor(horizon);
  EXPECT_EQ(descriptor.name(), "horizon");
  EXPECT_EQ(descriptor.type(), 3);
  EXPECT_EQ(descriptor.additional_constraints(), "unit: s; range: (0, 2]");
  ASSERT_EQ(descriptor.floating_point_range().size(), 1u);
  EXPECT_EQ(descriptor.floating_point_range()[0].to_value(), 2.0);
  EXPECT_TRUE(descriptor.integer_range().empty());
  EXPECT_FALSE(descriptor.read_only());

  ParameterDeclaration iterations;
  iterations.name = "pgs_max_iterations";
  iterations.type = ParameterType::kInteger;
  iterations.default_value = std::int64_t{100};
  iterations.range = NumericRange{1, 10000, false, false};
  const auto integer_descriptor = toDescriptor(iterations);
  ASSERT_EQ(integer_descriptor.integer_range().size(), 1u);
  EXPECT_EQ(integer_descriptor.integer_range()[0].from_value(), 1);
  EXPECT_EQ(integer_descriptor.integer_range()[0].to_value(), 10000);
}

}  // namespace
}  // namespace cdik::parameters
