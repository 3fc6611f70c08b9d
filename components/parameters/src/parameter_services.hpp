#pragma once
// The six rcl_interfaces parameter services: their ROS names and request/response types, one trait each,
// so that one responder template (server) and one requester template (client) serve all of them.

#include "rcl_interfaces/srv/DescribeParametersPubSubTypes.h"
#include "rcl_interfaces/srv/GetParameterTypesPubSubTypes.h"
#include "rcl_interfaces/srv/GetParametersPubSubTypes.h"
#include "rcl_interfaces/srv/ListParametersPubSubTypes.h"
#include "rcl_interfaces/srv/SetParametersAtomicallyPubSubTypes.h"
#include "rcl_interfaces/srv/SetParametersPubSubTypes.h"

namespace cdik::parameters::detail {

#define CDIK_PARAMETER_SERVICE(Trait, Type, ros_name)                                 \
  struct Trait {                                                                      \
    using Request = rcl_interfaces::srv::dds_::Type##_Request_;                       \
    using Response = rcl_interfaces::srv::dds_::Type##_Response_;                     \
    using RequestPubSubType = rcl_interfaces::srv::dds_::Type##_Request_PubSubType;   \
    using ResponsePubSubType = rcl_interfaces::srv::dds_::Type##_Response_PubSubType; \
    static constexpr const char* kName = ros_name;                                    \
  }

CDIK_PARAMETER_SERVICE(ListParametersService, ListParameters, "list_parameters");
CDIK_PARAMETER_SERVICE(GetParametersService, GetParameters, "get_parameters");
CDIK_PARAMETER_SERVICE(SetParametersService, SetParameters, "set_parameters");
CDIK_PARAMETER_SERVICE(SetParametersAtomicallyService, SetParametersAtomically, "set_parameters_atomically");
CDIK_PARAMETER_SERVICE(DescribeParametersService, DescribeParameters, "describe_parameters");
CDIK_PARAMETER_SERVICE(GetParameterTypesService, GetParameterTypes, "get_parameter_types");

#undef CDIK_PARAMETER_SERVICE

}  // namespace cdik::parameters::detail
