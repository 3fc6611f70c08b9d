#pragma once
// ROS 2 names as they appear on the DDS wire (see ../shared/NOTES-ros2-wire.md, "Names").

#include <string>
#include <vector>

namespace cdik::parameters {

/// "/" + "cdik" -> "/cdik", "/arm" + "cdik" -> "/arm/cdik". Throws std::invalid_argument for a namespace
/// not starting with '/' or a name that is empty or contains '/'.
std::string fullyQualifiedNodeName(const std::string& node_namespace, const std::string& node_name);

/// ROS topic "/a/b" (or "a/b") -> DDS topic "rt/a/b".
std::string ddsTopicName(const std::string& ros_topic);

/// rq/<node>/<service>Request and rr/<node>/<service>Reply, e.g. rq/cdik/set_parametersRequest.
std::string serviceRequestTopic(const std::string& node_fqn, const std::string& service);
std::string serviceReplyTopic(const std::string& node_fqn, const std::string& service);

/// The six services every ROS 2 node offers and that `ros2 param` waits for.
const std::vector<std::string>& parameterServiceNames();

/// The node's parameter topic, for peers whose DDS cannot talk to Fast DDS services: "<fqn>/parameter_updates"
/// carries rcl_interfaces/msg/Parameter, "<fqn>/parameter_update_results" cdik_msgs/msg/ParameterUpdateResult.
std::string parameterUpdatesTopic(const std::string& node_fqn);
std::string parameterUpdateResultsTopic(const std::string& node_fqn);

/// "/parameter_events": every node's parameter changes (rcl_interfaces/msg/ParameterEvent).
inline const char* const kParameterEventsTopic = "/parameter_events";

/// The ROS graph topic: no "rt/" prefix.
inline const char* const kDiscoveryInfoTopic = "ros_discovery_info";

}  // namespace cdik::parameters
