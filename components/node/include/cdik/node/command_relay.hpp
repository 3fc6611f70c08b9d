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

  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  std::uint64_t failedWrites() const { return failed_.load(std::memory_order_relaxed); }

 private:
  struct Command {
    core::SceneVector q;
    core::SceneVector qd;
    std::int64_t stamp_realtime_ns = 0;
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
  std::thread thread_;
};

}  // namespace cdik::node
