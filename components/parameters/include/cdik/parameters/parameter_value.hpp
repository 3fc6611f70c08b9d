#pragma once
// A ROS 2 parameter value in plain C++: one alternative per rcl_interfaces/msg/ParameterType, in type-code
// order, so that the variant index *is* the ROS type code and converting to and from the wire is a switch.

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cdik::parameters {

/// rcl_interfaces/msg/ParameterType (the constants are not on the wire; these are their values).
enum class ParameterType : std::uint8_t {
  kNotSet = 0,
  kBool = 1,
  kInteger = 2,
  kDouble = 3,
  kString = 4,
  kByteArray = 5,
  kBoolArray = 6,
  kIntegerArray = 7,
  kDoubleArray = 8,
  kStringArray = 9,
};

using ParameterValue =
    std::variant<std::monostate, bool, std::int64_t, double, std::string, std::vector<std::uint8_t>, std::vector<bool>,
                 std::vector<std::int64_t>, std::vector<double>, std::vector<std::string>>;

/// The ROS type of `value` (the variant index).
ParameterType typeOf(const ParameterValue& value);

/// The type code as ROS tools print it: "not set", "bool", "integer", "double", "string", "byte array", ...
std::string typeName(ParameterType type);

/// The type code named by a raw wire byte, or nullopt for a byte that is not a ROS parameter type.
std::optional<ParameterType> parameterTypeFromCode(std::uint8_t code);

/// A double in its shortest round-trip form, always recognisable as a real number ("1.0", "1e-10", "nan").
std::string formatDouble(double value);

/// `value` as a YAML flow scalar or sequence: 0.01, 3, true, "text", [a, b]. Strings are double-quoted.
/// The same text is what cdik-param prints, so a dump is valid YAML.
std::string formatValue(const ParameterValue& value);

/// A named value: one element of a set request, or of a ParameterEvent.
struct NamedValue {
  std::string name;
  ParameterValue value;
};

}  // namespace cdik::parameters
