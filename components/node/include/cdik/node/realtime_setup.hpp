#pragma once
// Optional real-time measures, each failing loudly when asked for and not granted (a loop that was meant to
// be SCHED_FIFO must not silently run SCHED_OTHER): mlockall(MCL_CURRENT | MCL_FUTURE) for the process,
// SCHED_FIFO at a priority and CPU pinning for the loop thread.

#include <sched.h>

#include <thread>

#include "cdik/node/node_config.hpp"

namespace cdik::node {

/// mlockall when loop.mlockall. Throws std::runtime_error with the errno text and what grants it.
void lockMemoryIfConfigured(const NodeConfig::Loop& loop);

/// SCHED_FIFO / CPU affinity of `thread` as loop.* says. Throws std::runtime_error when refused.
void applyLoopThreadPolicy(std::thread& thread, const NodeConfig::Loop& loop);

/// While alive, the calling thread is SCHED_FIFO at loop.dds_priority (when > 0), so that the threads it
/// creates (Fast DDS's, when the participant is created in this scope) inherit that policy; the caller's own
/// policy is restored on destruction. Throws std::runtime_error when refused.
class ScopedDdsThreadPolicy {
 public:
  explicit ScopedDdsThreadPolicy(const NodeConfig::Loop& loop);
  ~ScopedDdsThreadPolicy();
  ScopedDdsThreadPolicy(const ScopedDdsThreadPolicy&) = delete;
  ScopedDdsThreadPolicy& operator=(const ScopedDdsThreadPolicy&) = delete;

 private:
  bool changed_ = false;
  int old_policy_ = 0;
  sched_param old_parameters_{};
};

/// Touches `bytes` of the calling thread's stack so that its pages are resident before the first cycle.
void prefaultStack(std::size_t bytes) noexcept;

}  // namespace cdik::node
