#pragma once
// The messages the server publishes, built from its state: ParameterEvents (stamped with wall-clock time, as
// rclcpp stamps them with the node clock), SetParametersResult, and the parameter topic's update result.

#include <fastdds/rtps/common/SampleIdentity.h>

#include <string>
#include <vector>

#include "cdik/parameters/parameter_store.hpp"
#include "cdik_msgs/msg/ParameterUpdateResult.h"
#include "rcl_interfaces/msg/Parameter.h"
#include "rcl_interfaces/msg/ParameterEvent.h"
#include "rcl_interfaces/msg/SetParametersResult.h"

namespace cdik::parameters::detail {

/// Every parameter in new_parameters: what a node publishes when it declares its parameters.
rcl_interfaces::msg::dds_::ParameterEvent_ startupEvent(const std::string& node_fqn,
                                                        const std::vector<NamedValue>& parameters);
/// One accepted batch in changed_parameters.
rcl_interfaces::msg::dds_::ParameterEvent_ changeEvent(const std::string& node_fqn,
                                                       const std::vector<NamedValue>& batch);

rcl_interfaces::msg::dds_::SetParametersResult_ toWireResult(const BatchResult& result);

/// The outcome of one parameter-topic sample, identified by the sample's own identity.
cdik_msgs::msg::dds_::ParameterUpdateResult_ updateResult(const rcl_interfaces::msg::dds_::Parameter_& update,
                                                          const eprosima::fastrtps::rtps::SampleIdentity& request,
                                                          const BatchResult& result, const ParameterValue* value_after);

}  // namespace cdik::parameters::detail
