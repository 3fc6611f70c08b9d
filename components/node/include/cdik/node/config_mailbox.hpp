#pragma once
// How the controller parameters change at run time (the node's parameter server calls request()): any
// thread may request a new ControllerConfig; it is validated at once (range of every field, read-only fields
// unchanged, hold_timeout at least one loop period) and the loop adopts it at its next cycle boundary through
// a latest-value slot, without allocating, locking or waiting. Requesters are serialised among themselves by
// a mutex the loop never takes.
//
// Each accepted change carries a stamp (its number, when it was received, and which loop cycle was under way
// then), so the loop can report how many cycles after its receipt it adopted it (/cdik/status
// parameter_received_cycle / parameter_adopted_cycle). The loop announces each cycle with adopt(config,
// cycle, ...) right before it looks at the slot; request() reads the last announced cycle r right before it
// publishes. The change is therefore adopted in cycle r (announced, not yet looked), r + 1, or r + 2 (r + 1
// looked between that read and the publish): within 2 cycles of its receipt.

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "cdik/core/controller_config.hpp"
#include "cdik/node/latest_value_slot.hpp"

namespace cdik::node {

/// Where and when an accepted change was received (for the adoption figure).
struct ConfigChangeStamp {
  std::uint64_t change = 0;               ///< accepted changes since start-up: 1, 2, ... (0: the start-up config)
  std::uint64_t received_cycle = 0;       ///< the loop cycle under way when request() accepted it (0: none yet)
  std::int64_t received_ns = 0;           ///< CLOCK_MONOTONIC ns of that request()
  std::int64_t received_realtime_ns = 0;  ///< the same instant, CLOCK_REALTIME ns (for other processes)
};

class ConfigMailbox {
 public:
  explicit ConfigMailbox(const core::ControllerConfig& initial);

  /// Any thread. Empty when accepted (the loop uses it from its next cycle); else why not, naming the field,
  /// its value and the allowed range (or that the field is read-only).
  std::string request(const core::ControllerConfig& next);

  /// The last accepted config (what the loop runs now or from its next cycle). Any thread.
  core::ControllerConfig accepted() const;
  /// The stamp of the last accepted change (change 0 before any). Any thread.
  ConfigChangeStamp acceptedStamp() const;

  /// Loop thread only, at the start of cycle `cycle` (1, 2, ...): announces the cycle, then copies a newly
  /// accepted config into `config` and its stamp into `stamp`; true when it did. Wait-free.
  bool adopt(core::ControllerConfig& config, std::uint64_t cycle, ConfigChangeStamp& stamp) noexcept {
    // seq_cst: request() reads the cycle before it publishes; the loop announces it before it looks.
    loop_cycle_.store(cycle, std::memory_order_seq_cst);
    if (!slot_.update()) return false;
    config = slot_.front().config;
    stamp = slot_.front().stamp;
    return true;
  }

  /// Loop thread only: adopt() without announcing a cycle (tests).
  bool adopt(core::ControllerConfig& config) noexcept {
    ConfigChangeStamp stamp;
    return adopt(config, loop_cycle_.load(std::memory_order_relaxed), stamp);
  }

 private:
  struct Change {
    core::ControllerConfig config;
    ConfigChangeStamp stamp;
  };

  mutable std::mutex requester_mutex_;
  core::ControllerConfig accepted_;
  ConfigChangeStamp accepted_stamp_;
  std::atomic<std::uint64_t> loop_cycle_{0};
  LatestValueSlot<Change> slot_;
};

}  // namespace cdik::node
