#include "cdik/parameters/parameter_value.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <type_traits>

namespace cdik::parameters {
namespace {

// The variant index is the ROS type code; these pin the order so that a reordering fails to compile.
static_assert(std::is_same_v<std::variant_alternative_t<1, ParameterValue>, bool>);
static_assert(std::is_same_v<std::variant_alternative_t<2, ParameterValue>, std::int64_t>);
static_assert(std::is_same_v<std::variant_alternative_t<3, ParameterValue>, double>);
static_assert(std::is_same_v<std::variant_alternative_t<4, ParameterValue>, std::string>);
static_assert(std::is_same_v<std::variant_alternative_t<9, ParameterValue>, std::vector<std::string>>);
static_assert(std::variant_size_v<ParameterValue> == 10);

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string formatScalar(bool value) {
  return value ? "true" : "false";
}
std::string formatScalar(std::int64_t value) {
  return std::to_string(value);
}
std::string formatScalar(std::uint8_t value) {
  return std::to_string(static_cast<unsigned>(value));
}
std::string formatScalar(double value) {
  return formatDouble(value);
}
std::string formatScalar(const std::string& value) {
  return quoted(value);
}

template <typename Element>
std::string formatSequence(const std::vector<Element>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += formatScalar(static_cast<Element>(values[i]));
  }
  return out + "]";
}

}  // namespace

ParameterType typeOf(const ParameterValue& value) {
  return static_cast<ParameterType>(value.index());
}

std::string typeName(ParameterType type) {
  switch (type) {
    case ParameterType::kNotSet:
      return "not set";
    case ParameterType::kBool:
      return "bool";
    case ParameterType::kInteger:
      return "integer";
    case ParameterType::kDouble:
      return "double";
    case ParameterType::kString:
      return "string";
    case ParameterType::kByteArray:
      return "byte array";
    case ParameterType::kBoolArray:
      return "bool array";
    case ParameterType::kIntegerArray:
      return "integer array";
    case ParameterType::kDoubleArray:
      return "double array";
    case ParameterType::kStringArray:
      return "string array";
  }
  return "type " + std::to_string(static_cast<unsigned>(type));
}

std::optional<ParameterType> parameterTypeFromCode(std::uint8_t code) {
  if (code > static_cast<std::uint8_t>(ParameterType::kStringArray)) return std::nullopt;
  return static_cast<ParameterType>(code);
}

std::string formatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  std::string text(buffer, result.ptr);
  // "1" would read back as an integer (in YAML and in ROS parameter files): keep the real type visible.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

std::string formatValue(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return "null";
        } else if constexpr (std::is_same_v<T, std::vector<std::uint8_t>> || std::is_same_v<T, std::vector<bool>> ||
                             std::is_same_v<T, std::vector<std::int64_t>> || std::is_same_v<T, std::vector<double>> ||
                             std::is_same_v<T, std::vector<std::string>>) {
          return formatSequence(v);
        } else {
          return formatScalar(v);
        }
      },
      value);
}

}  // namespace cdik::parameters
