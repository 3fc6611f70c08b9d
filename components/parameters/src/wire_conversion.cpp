#include "cdik/parameters/wire_conversion.hpp"

#include <cmath>

namespace cdik::parameters {

using rcl_interfaces::msg::dds_::ParameterValue_;

std::optional<ParameterValue> fromWire(const ParameterValue_& wire) {
  const std::optional<ParameterType> type = parameterTypeFromCode(wire.type());
  if (!type) return std::nullopt;
  switch (*type) {
    case ParameterType::kNotSet:
      return ParameterValue{};
    case ParameterType::kBool:
      return ParameterValue{wire.bool_value()};
    case ParameterType::kInteger:
      return ParameterValue{wire.integer_value()};
    case ParameterType::kDouble:
      return ParameterValue{wire.double_value()};
    case ParameterType::kString:
      return ParameterValue{wire.string_value()};
    case ParameterType::kByteArray:
      return ParameterValue{wire.byte_array_value()};
    case ParameterType::kBoolArray:
      return ParameterValue{wire.bool_array_value()};
    case ParameterType::kIntegerArray:
      return ParameterValue{wire.integer_array_value()};
    case ParameterType::kDoubleArray:
      return ParameterValue{wire.double_array_value()};
    case ParameterType::kStringArray:
      return ParameterValue{wire.string_array_value()};
  }
  return std::nullopt;
}

ParameterValue_ toWire(const ParameterValue& value) {
  ParameterValue_ wire;
  wire.type(static_cast<uint8_t>(typeOf(value)));
  switch (typeOf(value)) {
    case ParameterType::kNotSet:
      break;
    case ParameterType::kBool:
      wire.bool_value(std::get<bool>(value));
      break;
    case ParameterType::kInteger:
      wire.integer_value(std::get<std::int64_t>(value));
      break;
    case ParameterType::kDouble:
      wire.double_value(std::get<double>(value));
      break;
    case ParameterType::kString:
      wire.string_value(std::get<std::string>(value));
      break;
    case ParameterType::kByteArray:
      wire.byte_array_value(std::get<std::vector<std::uint8_t>>(value));
      break;
    case ParameterType::kBoolArray:
      wire.bool_array_value(std::get<std::vector<bool>>(value));
      break;
    case ParameterType::kIntegerArray:
      wire.integer_array_value(std::get<std::vector<std::int64_t>>(value));
      break;
    case ParameterType::kDoubleArray:
      wire.double_array_value(std::get<std::vector<double>>(value));
      break;
    case ParameterType::kStringArray:
      wire.string_array_value(std::get<std::vector<std::string>>(value));
      break;
  }
  return wire;
}

rcl_interfaces::msg::dds_::Parameter_ toWire(const NamedValue& parameter) {
  rcl_interfaces::msg::dds_::Parameter_ wire;
  wire.name(parameter.name);
  wire.value(toWire(parameter.value));
  return wire;
}

rcl_interfaces::msg::dds_::ParameterDescriptor_ toDescriptor(const ParameterDeclaration& declaration) {
  rcl_interfaces::msg::dds_::ParameterDescriptor_ descriptor;
  descriptor.name(declaration.name);
  descriptor.type(static_cast<uint8_t>(declaration.type));
  descriptor.description(declaration.description);
  descriptor.additional_constraints(additionalConstraints(declaration));
  descriptor.read_only(declaration.read_only);
  descriptor.dynamic_typing(false);
  if (declaration.range) {
    const bool integer =
        declaration.type == ParameterType::kInteger || declaration.type == ParameterType::kIntegerArray;
    if (integer) {
      // The closed integer interval that the (possibly exclusive) real bounds allow.
      rcl_interfaces::msg::dds_::IntegerRange_ range;
      const double low = declaration.range->min_exclusive ? std::floor(declaration.range->min_value) + 1
                                                          : std::ceil(declaration.range->min_value);
      const double high = declaration.range->max_exclusive ? std::ceil(declaration.range->max_value) - 1
                                                           : std::floor(declaration.range->max_value);
      range.from_value(static_cast<int64_t>(low));
      range.to_value(static_cast<int64_t>(high));
      range.step(0);
      descriptor.integer_range({range});
    } else {
      rcl_interfaces::msg::dds_::FloatingPointRange_ range;
      range.from_value(declaration.range->min_value);
      range.to_value(declaration.range->max_value);
      range.step(0.0);
      descriptor.floating_point_range({range});
    }
  }
  return descriptor;
}

}  // namespace cdik::parameters
