#pragma once
// How the controller parameters change at run time (the parameter services of issue 6 call request()):
// any thread may request a new ControllerConfig; it is validated at once (range of every field, read-only
// fields unchanged) and the loop adopts it at its next cycle boundary through a latest-value slot, without
// allocating, locking or waiting. Requesters are serialised among themselves by a mutex the loop never takes.

#include <mutex>
#include <string>

#include "cdik/core/controller_config.hpp"
#include "cdik/node/latest_value_slot.hpp"

namespace cdik::node {

class ConfigMailbox {
 public:
  explicit ConfigMailbox(const core::ControllerConfig& initial);

  /// Any thread. Empty when accepted (the loop uses it from its next cycle); else why not, naming the field,
  /// its value and the allowed range (or that the field is read-only).
  std::string request(const core::ControllerConfig& next);

  /// The last accepted config (what the loop runs now or from its next cycle). Any thread.
  core::ControllerConfig accepted() const;

  /// Loop thread only: copies a newly accepted config into `config`; true when it did. Wait-free.
  bool adopt(core::ControllerConfig& config) noexcept {
    if (!slot_.update()) return false;
    config = slot_.front();
    return true;
  }

 private:
  mutable std::mutex requester_mutex_;
  core::ControllerConfig accepted_;
  LatestValueSlot<core::ControllerConfig> slot_;
};

}  // namespace cdik::node
