#pragma once
// The parameter server's own ROS names. The general ROS 2 naming rules (node names, topic resolution, the DDS
// topics of topics and services) are cdik_ros_dds's (cdik/ros_dds/names.hpp).

#include <string>
#include <vector>

#include "cdik/ros_dds/names.hpp"

namespace cdik::parameters {

using ros_dds::ddsTopicName;
using ros_dds::fullyQualifiedNodeName;
using ros_dds::kDiscoveryInfoTopic;
using ros_dds::kParameterEventsTopic;
using ros_dds::serviceReplyTopic;
using ros_dds::serviceRequestTopic;

/// The six services every ROS 2 node offers and that `ros2 param` waits for.
const std::vector<std::string>& parameterServiceNames();

/// The node's parameter topic, for peers whose DDS cannot talk to Fast DDS services: "<fqn>/parameter_updates"
/// carries rcl_interfaces/msg/Parameter, "<fqn>/parameter_update_results" cdik_msgs/msg/ParameterUpdateResult.
std::string parameterUpdatesTopic(const std::string& node_fqn);
std::string parameterUpdateResultsTopic(const std::string& node_fqn);

}  // namespace cdik::parameters
