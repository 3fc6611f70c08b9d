#include "cdik/parameters/ros_names.hpp"

#include <stdexcept>

namespace cdik::parameters {

std::string fullyQualifiedNodeName(const std::string& node_namespace, const std::string& node_name) {
  if (node_namespace.empty() || node_namespace.front() != '/') {
    throw std::invalid_argument("node namespace '" + node_namespace + "' must start with '/'");
  }
  if (node_name.empty() || node_name.find('/') != std::string::npos) {
    throw std::invalid_argument("node name '" + node_name + "' must be non-empty and contain no '/'");
  }
  std::string ns = node_namespace;
  while (ns.size() > 1 && ns.back() == '/') ns.pop_back();
  return (ns == "/" ? "" : ns) + "/" + node_name;
}

std::string ddsTopicName(const std::string& ros_topic) {
  return "rt" + (ros_topic.empty() || ros_topic.front() != '/' ? "/" + ros_topic : ros_topic);
}

std::string serviceRequestTopic(const std::string& node_fqn, const std::string& service) {
  return "rq" + node_fqn + "/" + service + "Request";
}

std::string serviceReplyTopic(const std::string& node_fqn, const std::string& service) {
  return "rr" + node_fqn + "/" + service + "Reply";
}

const std::vector<std::string>& parameterServiceNames() {
  static const std::vector<std::string> names = {"list_parameters",     "get_parameters",
                                                 "set_parameters",      "set_parameters_atomically",
                                                 "describe_parameters", "get_parameter_types"};
  return names;
}

std::string parameterUpdatesTopic(const std::string& node_fqn) {
  return node_fqn + "/parameter_updates";
}

std::string parameterUpdateResultsTopic(const std::string& node_fqn) {
  return node_fqn + "/parameter_update_results";
}

}  // namespace cdik::parameters
