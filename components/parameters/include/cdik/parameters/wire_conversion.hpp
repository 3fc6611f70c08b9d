#pragma once
// Conversions between cdik's parameter types and the rcl_interfaces types on the DDS wire.

#include <optional>

#include "cdik/parameters/parameter_declaration.hpp"
#include "cdik/parameters/parameter_value.hpp"
#include "rcl_interfaces/msg/Parameter.h"
#include "rcl_interfaces/msg/ParameterDescriptor.h"
#include "rcl_interfaces/msg/ParameterValue.h"

namespace cdik::parameters {

/// The field that `wire.type` selects; nullopt when the type byte is not a ROS parameter type (> 9).
std::optional<ParameterValue> fromWire(const rcl_interfaces::msg::dds_::ParameterValue_& wire);

/// `value` with its type byte set and only the matching field filled, as rclcpp writes it.
rcl_interfaces::msg::dds_::ParameterValue_ toWire(const ParameterValue& value);
rcl_interfaces::msg::dds_::Parameter_ toWire(const NamedValue& parameter);

/// The ROS descriptor of `declaration`: the range as floating_point_range / integer_range (step 0), the unit
/// and the exact interval (ROS ranges are inclusive) in additional_constraints.
rcl_interfaces::msg::dds_::ParameterDescriptor_ toDescriptor(const ParameterDeclaration& declaration);

}  // namespace cdik::parameters
