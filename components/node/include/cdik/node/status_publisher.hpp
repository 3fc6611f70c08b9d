#pragma once
// The status thread: at status.rate it turns the loop's latest snapshot into a cdik_msgs/Status on
// /cdik/status (RELIABLE), logs what the loop left in its event ring (state changes, overruns with their
// cause, late wake-ups), and appends the loop's per-cycle timing records to the timing log. Everything that
// formats strings or allocates for the status happens here, never in the loop.

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cdik/core/scene_model.hpp"
#include "cdik/node/command_relay.hpp"
#include "cdik/node/control_loop.hpp"
#include "cdik/node/input_rejections.hpp"
#include "cdik_msgs/msg/Status.h"

namespace cdik::node {

struct StatusCounters {
  std::function<std::uint64_t()> pose_deadline_misses;     ///< requested deadline missed, all pose readers
  std::function<std::uint64_t()> command_deadline_misses;  ///< offered deadline missed, the command writer
  /// The command relay's write timing (command.writer_thread); unset without a relay.
  std::function<CommandWriteTiming()> command_write_timing;
};

class StatusPublisher {
 public:
  StatusPublisher(eprosima::fastdds::dds::DataWriter* writer, const core::SceneModel& model, std::string scene_frame,
                  double rate_hz, InputRejections& rejections, StatusCounters counters, std::string timing_csv_path);
  ~StatusPublisher();

  void start();
  /// Before the loop runs: what start-up is doing (shown as hold_reason with state STARTING).
  void setStartupPhase(const std::string& phase);
  /// The loop whose snapshots to publish from now on (set once, before its thread starts).
  void attachLoop(ControlLoop* loop);
  /// Called from the status thread after each status whose cycle count grew since the last call: the loop's
  /// health as the service watchdog sees it (service_notify.hpp). Set before start().
  void setLoopAliveCallback(std::function<void()> callback);
  /// Stops the thread, then publishes the loop's last (STOPPED) snapshot and waits up to `ack_timeout_s`
  /// for reliable readers to acknowledge it.
  void stopAndPublishFinal(double ack_timeout_s);

  /// One status now (the thread calls it at the rate; tests may call it directly).
  void publishOnce();

 private:
  void run();
  void drainEvents();
  /// Logs the relay's late writes when their count grew: at once the first time, then at most once a second;
  /// `last_account`: now, whatever the last log's time (the stop's last account).
  void reportWriteTiming(bool last_account = false);
  void drainTiming();
  void reportLoopProgress();
  std::string pairText(int pair, int body_a) const;
  /// Logs a chain's tracking condition when it changed (blocked, out of reach, following again).
  void logCondition(std::size_t chain, const cdik_msgs::msg::dds_::ChainStatus_& status);

  eprosima::fastdds::dds::DataWriter* writer_;
  const core::SceneModel& model_;
  std::string scene_frame_;
  double rate_hz_;
  InputRejections& rejections_;
  StatusCounters counters_;
  std::string timing_csv_path_;
  std::ofstream timing_csv_;
  std::function<void()> loop_alive_;
  std::uint64_t cycles_at_last_alive_ = 0;

  std::atomic<ControlLoop*> loop_{nullptr};
  std::mutex phase_mutex_;
  std::string startup_phase_ = "starting";
  cdik_msgs::msg::dds_::Status_ status_;
  std::uint64_t slow_write_gaps_logged_ = 0;
  std::int64_t slow_write_log_ns_ = 0;
  std::uint64_t late_wakeups_logged_ = 0;
  std::int64_t late_wakeup_log_ns_ = 0;
  std::uint64_t step_changes_ = 0;
  std::int64_t step_change_log_ns_ = 0;
  std::uint64_t pose_deadline_misses_logged_ = 0;
  std::int64_t deadline_log_ns_ = 0;
  struct LoggedCondition {
    std::string condition;  ///< empty: none published yet
    std::uint32_t episodes = 0;
  };
  std::array<LoggedCondition, core::kMaxChains> logged_conditions_;

  std::mutex stop_mutex_;
  std::condition_variable stop_signal_;
  bool stop_requested_ = false;
  std::thread thread_;
};

}  // namespace cdik::node
