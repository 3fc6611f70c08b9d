#pragma once
// The read-only parameter services as pure functions of the store: list, get, describe, get types.
// Unknown names answer as ROS's wire types allow: a NOT_SET value, a NOT_SET type, a descriptor with only the
// name (rclcpp would fail the whole call; one unknown name should not hide the others).

#include <string>
#include <vector>

#include "cdik/parameters/parameter_store.hpp"
#include "parameter_services.hpp"
#include "rcl_interfaces/msg/Parameter.h"

namespace cdik::parameters::detail {

ListParametersService::Response answerList(const ParameterStore& store, const ListParametersService::Request& request);
GetParametersService::Response answerGet(const ParameterStore& store, const GetParametersService::Request& request);
DescribeParametersService::Response answerDescribe(const ParameterStore& store,
                                                   const DescribeParametersService::Request& request);
GetParameterTypesService::Response answerGetTypes(const ParameterStore& store,
                                                  const GetParameterTypesService::Request& request);

/// A wire parameter as a NamedValue, or the reason it cannot be one (a type byte that is no ROS type).
struct DecodedParameter {
  NamedValue parameter;
  std::string problem;
};
DecodedParameter decodeParameter(const rcl_interfaces::msg::dds_::Parameter_& wire);

}  // namespace cdik::parameters::detail
