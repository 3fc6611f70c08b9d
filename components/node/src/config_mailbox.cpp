#include "cdik/node/config_mailbox.hpp"

#include <stdexcept>

namespace cdik::node {

ConfigMailbox::ConfigMailbox(const core::ControllerConfig& initial) : accepted_(initial), slot_(initial) {}

std::string ConfigMailbox::request(const core::ControllerConfig& next) {
  try {
    next.validate();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  std::lock_guard<std::mutex> lock(requester_mutex_);
  for (const core::ParameterSpec& spec : core::controllerParameterSpecs()) {
    if (!spec.read_only) continue;
    const double now = core::parameterValue(accepted_, spec);
    const double wanted = core::parameterValue(next, spec);
    if (now != wanted) {
      return std::string(spec.name) + " is read-only at run time (it is " + std::to_string(now) + ", requested " +
             std::to_string(wanted) + ")";
    }
  }
  accepted_ = next;
  slot_.publish(next);
  return "";
}

core::ControllerConfig ConfigMailbox::accepted() const {
  std::lock_guard<std::mutex> lock(requester_mutex_);
  return accepted_;
}

}  // namespace cdik::node
