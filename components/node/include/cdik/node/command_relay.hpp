#pragma once
// The loop's CommandSink when the command is written from a thread of its own (command.writer_thread): the loop
// hands each command over wait-free (a latest-value slot and a futex bump, no allocation, no lock) and the
// cdik-cmd-write thread writes it with the CommandWriter. Why: the default command writer is RELIABLE (ROS 2's
// default subscribers ask for it), and Fast DDS 2.9's reliable write() allocates on every call (StatefulWriter
// builds std::function closures per matched reader, 10 allocations a write, measured): that must not run on the
// 125 Hz loop. The thread runs with the loop's scheduling policy and CPU, so it writes as soon as the loop sleeps.
// Newer commands replace one not yet written (KEEP_LAST 1 on the wire anyway).

#include <atomic>
#include <cstdint>
#include <thread>

#include "cdik/node/control_loop.hpp"
#include "cdik/node/latest_value_slot.hpp"
#include "cdik/node/loop_wakeup.hpp"
#include "cdik/node/node_config.hpp"

namespace cdik::node {

/// How the relay's writes went: what tells a late write of cdik's own (its thread or Fast DDS's write()) from a
/// deadline miss that Fast DDS counted late or a delivery delay further on.
struct CommandWriteTiming {
  std::uint64_t slow_gaps = 0;      ///< write-to-write intervals over the gap threshold (the offered deadline)
  double longest_gap_s = 0.0;       ///< the longest write-to-write interval, s
  double longest_write_s = 0.0;     ///< the longest DDS write() call, s
  double longest_handover_s = 0.0;  ///< the longest time from the loop's hand-over to the write's start, s
  /// The most recent slow gap taken apart (0 until one): gap = the loop's interval between the two hand-overs
  /// + this command's delay (hand-over to write start, then the write() call) - the previous command's delay.
  /// A loop on time with a delay grown by more than the allowance is the relay's or its write()'s doing.
  double last_slow_gap_s = 0.0;
  double last_slow_loop_interval_s = 0.0;   ///< between the two commands' hand-overs by the loop, s
  double last_slow_handover_s = 0.0;        ///< this command: hand-over to write start, s
  double last_slow_write_s = 0.0;           ///< this command: the write() call, s
  double last_slow_previous_delay_s = 0.0;  ///< the previous command: hand-over to the end of its write(), s
};

class CommandRelay final : public CommandSink {
 public:
  /// `writer` does the DDS write on the relay thread; it must outlive the relay.
  CommandRelay(CommandSink& writer, Eigen::Index dof);
  ~CommandRelay() override;
  CommandRelay(const CommandRelay&) = delete;
  CommandRelay& operator=(const CommandRelay&) = delete;

  /// Starts the thread with the loop's policy (SCHED_FIFO, priority, CPU as configured; throws like the loop).
  void start(const NodeConfig::Loop& loop);
  /// Writes what is still waiting and joins the thread (the final zero-velocity command is never lost).
  void stop();

  /// Loop: wait-free hand-over; true (a failed write is counted by failedWrites()).
  bool publishCommand(const core::SceneVector& q, const core::SceneVector& qd,
                      std::int64_t stamp_realtime_ns) noexcept override;

  /// Write-to-write intervals longer than this count as slow gaps (set before start(); 0: none counted).
  void setSlowGapThreshold(double seconds) { slow_gap_threshold_ns_ = static_cast<std::int64_t>(seconds * 1e9); }
  /// Any thread; the figures since the start.
  CommandWriteTiming writeTiming() const;

  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  std::uint64_t failedWrites() const { return failed_.load(std::memory_order_relaxed); }

 private:
  struct Command {
    core::SceneVector q;
    core::SceneVector qd;
    std::int64_t stamp_realtime_ns = 0;
    std::int64_t handover_monotonic_ns = 0;
  };

  void run();
  void writePending();

  CommandSink& writer_;
  LatestValueSlot<Command> slot_;
  LoopWakeup wake_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> go_{0};  // 1: run, -1: abandon (the policy could not be applied)
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> failed_{0};
  // Write timing: written by the relay thread only (relaxed: figures for logs), read by any.
  std::int64_t slow_gap_threshold_ns_ = 0;
  std::int64_t last_write_end_ns_ = 0;  // relay thread only
  std::int64_t last_handover_ns_ = 0;   // relay thread only: the previous written command's hand-over
  std::atomic<std::uint64_t> slow_gaps_{0};
  std::atomic<std::int64_t> longest_gap_ns_{0};
  std::atomic<std::int64_t> longest_write_ns_{0};
  std::atomic<std::int64_t> longest_handover_ns_{0};
  // The last slow gap's parts (each field atomic; a reader may see two gaps' fields mixed: figures for logs).
  std::atomic<std::int64_t> slow_gap_ns_{0}, slow_loop_interval_ns_{0}, slow_handover_ns_{0}, slow_write_ns_{0},
      slow_previous_delay_ns_{0};
  std::thread thread_;
};

}  // namespace cdik::node
