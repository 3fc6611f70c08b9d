#include "cdik/parameters/ros_names.hpp"

namespace cdik::parameters {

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
