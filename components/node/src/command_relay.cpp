#include "cdik/node/command_relay.hpp"

#include <pthread.h>

#include "cdik/node/clock.hpp"
#include "cdik/node/realtime_setup.hpp"

namespace cdik::node {

namespace {

constexpr std::int64_t kIdleWaitNs = 100'000'000;  // re-check the stop flag this often when no command comes

}  // namespace

CommandRelay::CommandRelay(CommandSink& writer, Eigen::Index dof)
    : writer_(writer), slot_(Command{core::SceneVector::Zero(dof), core::SceneVector::Zero(dof), 0}) {}

CommandRelay::~CommandRelay() {
  stop();
}

void CommandRelay::start(const NodeConfig::Loop& loop) {
  if (thread_.joinable()) return;
  // The thread waits for its policy before its first write, as the loop does.
  thread_ = std::thread([this] {
    while (go_.load(std::memory_order_acquire) == 0) std::this_thread::sleep_for(std::chrono::microseconds(100));
    if (go_.load() < 0) return;
    pthread_setname_np(pthread_self(), "cdik-cmd-write");
    prefaultStack(64 * 1024);
    run();
  });
  try {
    applyLoopThreadPolicy(thread_, loop);
  } catch (...) {
    go_.store(-1, std::memory_order_release);
    thread_.join();
    throw;
  }
  go_.store(1, std::memory_order_release);
}

void CommandRelay::stop() {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  wake_.notify();
  thread_.join();
  writePending();  // a command handed over after the thread's last look
}

bool CommandRelay::publishCommand(const core::SceneVector& q, const core::SceneVector& qd,
                                  std::int64_t stamp_realtime_ns) noexcept {
  Command& next = slot_.back();
  next.q = q;
  next.qd = qd;
  next.stamp_realtime_ns = stamp_realtime_ns;
  next.handover_monotonic_ns = monotonicNs();
  slot_.publish();
  wake_.notify();
  return true;
}

namespace {

void keepLongest(std::atomic<std::int64_t>& longest, std::int64_t value) {
  if (value > longest.load(std::memory_order_relaxed)) longest.store(value, std::memory_order_relaxed);
}

}  // namespace

void CommandRelay::writePending() {
  if (!slot_.update()) return;
  const Command& command = slot_.front();
  const std::int64_t write_start = monotonicNs();
  if (writer_.publishCommand(command.q, command.qd, command.stamp_realtime_ns)) {
    written_.fetch_add(1, std::memory_order_relaxed);
  } else {
    failed_.fetch_add(1, std::memory_order_relaxed);
  }
  const std::int64_t write_end = monotonicNs();
  keepLongest(longest_write_ns_, write_end - write_start);
  keepLongest(longest_handover_ns_, write_start - command.handover_monotonic_ns);
  if (last_write_end_ns_ != 0) {
    const std::int64_t gap = write_end - last_write_end_ns_;
    keepLongest(longest_gap_ns_, gap);
    if (slow_gap_threshold_ns_ > 0 && gap > slow_gap_threshold_ns_) {
      slow_gap_ns_.store(gap, std::memory_order_relaxed);
      slow_loop_interval_ns_.store(command.handover_monotonic_ns - last_handover_ns_, std::memory_order_relaxed);
      slow_handover_ns_.store(write_start - command.handover_monotonic_ns, std::memory_order_relaxed);
      slow_write_ns_.store(write_end - write_start, std::memory_order_relaxed);
      slow_previous_delay_ns_.store(last_write_end_ns_ - last_handover_ns_, std::memory_order_relaxed);
      slow_gaps_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  last_write_end_ns_ = write_end;
  last_handover_ns_ = command.handover_monotonic_ns;
}

CommandWriteTiming CommandRelay::writeTiming() const {
  CommandWriteTiming timing;
  timing.slow_gaps = slow_gaps_.load(std::memory_order_relaxed);
  timing.longest_gap_s = static_cast<double>(longest_gap_ns_.load(std::memory_order_relaxed)) * 1e-9;
  timing.longest_write_s = static_cast<double>(longest_write_ns_.load(std::memory_order_relaxed)) * 1e-9;
  timing.longest_handover_s = static_cast<double>(longest_handover_ns_.load(std::memory_order_relaxed)) * 1e-9;
  const auto seconds = [](const std::atomic<std::int64_t>& ns) {
    return static_cast<double>(ns.load(std::memory_order_relaxed)) * 1e-9;
  };
  timing.last_slow_gap_s = seconds(slow_gap_ns_);
  timing.last_slow_loop_interval_s = seconds(slow_loop_interval_ns_);
  timing.last_slow_handover_s = seconds(slow_handover_ns_);
  timing.last_slow_write_s = seconds(slow_write_ns_);
  timing.last_slow_previous_delay_s = seconds(slow_previous_delay_ns_);
  return timing;
}

void CommandRelay::run() {
  while (true) {
    const std::uint32_t seen = wake_.sequence();
    writePending();
    if (stopping_.load(std::memory_order_acquire)) return;
    wake_.waitUntil(seen, monotonicNs() + kIdleWaitNs);
  }
}

}  // namespace cdik::node
