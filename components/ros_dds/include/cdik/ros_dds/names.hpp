#pragma once
// ROS 2 names and how they appear on the DDS wire (../shared/NOTES-ros2-wire.md, "Names"): one account for
// every component. Names are validated as ROS 2 does (rcl's topic name rules); a name that ROS would refuse
// throws std::invalid_argument saying which rule it breaks.

#include <string>

namespace cdik::ros_dds {

/// "/" + "cdik" -> "/cdik", "/arm" + "cdik" -> "/arm/cdik". Throws for a namespace that is not absolute or
/// not a valid name, and for a node name that is empty, has a '/' or characters outside [A-Za-z0-9_].
std::string fullyQualifiedNodeName(const std::string& node_namespace, const std::string& node_name);

/// A topic or service name resolved as rcl does: absolute "/a/b" as is, relative "a/b" in the node's
/// namespace ("/ns/a/b"), private "~/a" under the node ("/ns/node/a"). `node_fqn` is fullyQualifiedNodeName().
std::string resolveName(const std::string& name, const std::string& node_fqn);

/// Why `name` is not an absolute, valid ROS 2 name (tokens of [A-Za-z0-9_] not starting with a digit, separated
/// by single '/', no trailing '/'), e.g. "is not absolute; ..."; empty when it is one.
std::string whyNotAbsoluteName(const std::string& name);

/// Throws std::invalid_argument with whyNotAbsoluteName() unless `name` is an absolute, valid ROS 2 name.
void requireAbsoluteName(const std::string& name);

/// "/a/b" -> "rt/a/b", the DDS topic of an absolute ROS topic (throws for a relative or invalid one: resolve
/// it first).
std::string ddsTopicName(const std::string& absolute_topic);

/// rq/<node>/<service>Request and rr/<node>/<service>Reply, e.g. rq/cdik/set_parametersRequest.
std::string serviceRequestTopic(const std::string& node_fqn, const std::string& service);
std::string serviceReplyTopic(const std::string& node_fqn, const std::string& service);

/// "/parameter_events": every node's parameter changes (rcl_interfaces/msg/ParameterEvent).
inline const char* const kParameterEventsTopic = "/parameter_events";

/// The ROS graph topic: no "rt/" prefix.
inline const char* const kDiscoveryInfoTopic = "ros_discovery_info";

}  // namespace cdik::ros_dds
