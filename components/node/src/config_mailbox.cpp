#include "cdik/node/config_mailbox.hpp"

#include <stdexcept>

#include "cdik/node/clock.hpp"

namespace cdik::node {

ConfigMailbox::ConfigMailbox(const core::ControllerConfig& initial)
    : accepted_(initial), slot_(Change{initial, ConfigChangeStamp{}}) {}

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
  // The start-up check of the node (node.cpp) holds at run time too: a shorter hold_timeout would hold
  // every cycle, the operator's poses arriving once a period.
  if (next.hold_timeout < next.loopPeriod()) {
    return "hold_timeout = " + std::to_string(next.hold_timeout) + " s is shorter than the loop period " +
           std::to_string(next.loopPeriod()) + " s: every cycle would hold; allowed: at least one period";
  }
  Change& change = slot_.back();
  change.config = next;
  change.stamp.change = accepted_stamp_.change + 1;
  change.stamp.received_ns = monotonicNs();
  change.stamp.received_realtime_ns = realtimeNs();
  // The cycle under way, read right before the publish (see the header): the two are adjacent, so the
  // figure counts the cycles from the receipt, not from a requester preempted in between.
  change.stamp.received_cycle = loop_cycle_.load(std::memory_order_seq_cst);
  accepted_ = next;
  accepted_stamp_ = change.stamp;
  slot_.publish();
  return "";
}

core::ControllerConfig ConfigMailbox::accepted() const {
  std::lock_guard<std::mutex> lock(requester_mutex_);
  return accepted_;
}

ConfigChangeStamp ConfigMailbox::acceptedStamp() const {
  std::lock_guard<std::mutex> lock(requester_mutex_);
  return accepted_stamp_;
}

}  // namespace cdik::node
