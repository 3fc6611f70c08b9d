#pragma once
// Optional real-time measures, each failing loudly when asked for and not granted (a loop that was meant to
// be SCHED_FIFO must not silently run SCHED_OTHER): mlockall(MCL_CURRENT | MCL_FUTURE) for the process,
// SCHED_FIFO at a priority and CPU pinning for the loop thread.

#include <thread>

#include "cdik/node/node_config.hpp"

namespace cdik::node {

/// mlockall when loop.mlockall. Throws std::runtime_error with the errno text and what grants it.
void lockMemoryIfConfigured(const NodeConfig::Loop& loop);

/// SCHED_FIFO / CPU affinity of `thread` as loop.* says. Throws std::runtime_error when refused.
void applyLoopThreadPolicy(std::thread& thread, const NodeConfig::Loop& loop);

/// Touches `bytes` of the calling thread's stack so that its pages are resident before the first cycle.
void prefaultStack(std::size_t bytes) noexcept;

}  // namespace cdik::node
