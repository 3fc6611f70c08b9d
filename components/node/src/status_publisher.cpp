#include "cdik/node/status_publisher.hpp"

#include <pthread.h>

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>

#include "cdik/node/clock.hpp"
#include "cdik/node/dds_support.hpp"

namespace cdik::node {
namespace {

const char* triggerName(std::uint8_t trigger) {
  switch (static_cast<CycleTrigger>(trigger)) {
    case CycleTrigger::kTimer:
      return "timer";
    case CycleTrigger::kPose:
      return "pose";
    case CycleTrigger::kWatchdog:
      return "watchdog";
  }
  return "?";
}

}  // namespace

StatusPublisher::StatusPublisher(eprosima::fastdds::dds::DataWriter* writer, const core::SceneModel& model,
                                 std::string scene_frame, double rate_hz, InputRejections& rejections,
                                 StatusCounters counters, std::string timing_csv_path)
    : writer_(writer),
      model_(model),
      scene_frame_(std::move(scene_frame)),
      rate_hz_(rate_hz),
      rejections_(rejections),
      counters_(std::move(counters)),
      timing_csv_path_(std::move(timing_csv_path)) {
  if (!timing_csv_path_.empty()) {
    timing_csv_.open(timing_csv_path_);
    if (!timing_csv_) throw std::runtime_error("logging.timing_csv: cannot write '" + timing_csv_path_ + "'");
    timing_csv_ << "cycle,wake_s,lateness_us,step_us,publish_us,cycle_us,cpu_us,trigger,state,step_status,stamp_s\n";
    // Reopened in append mode (O_APPEND): after logrotate's copytruncate the lines go to the file's new end, not
    // to the old offset behind a hole of zeros (deploy/logrotate/cdik).
    timing_csv_.close();
    timing_csv_.open(timing_csv_path_, std::ios::app);
    if (!timing_csv_) throw std::runtime_error("logging.timing_csv: cannot write '" + timing_csv_path_ + "'");
  }
  status_.chains().resize(model_.chains.size());
  for (std::size_t c = 0; c < model_.chains.size(); ++c) status_.chains()[c].chain(model_.chains[c].name);
}

StatusPublisher::~StatusPublisher() {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stop_requested_ = true;
  }
  stop_signal_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void StatusPublisher::start() {
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "cdik-status");
    run();
  });
}

void StatusPublisher::setStartupPhase(const std::string& phase) {
  std::lock_guard<std::mutex> lock(phase_mutex_);
  startup_phase_ = phase;
}

void StatusPublisher::attachLoop(ControlLoop* loop) {
  loop_.store(loop, std::memory_order_release);
}

void StatusPublisher::setLoopAliveCallback(std::function<void()> callback) {
  loop_alive_ = std::move(callback);
}

void StatusPublisher::reportLoopProgress() {
  if (!loop_alive_ || loop_.load(std::memory_order_acquire) == nullptr) return;
  // publishOnce() took the cycle count from the loop's newest snapshot: unchanged when the loop made no cycle.
  const std::uint64_t cycles = status_.cycle_count();
  if (cycles == cycles_at_last_alive_) return;
  cycles_at_last_alive_ = cycles;
  loop_alive_();
}

void StatusPublisher::run() {
  const auto period = std::chrono::nanoseconds(secondsToNs(1.0 / rate_hz_));
  auto next = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(stop_mutex_);
  while (!stop_requested_) {
    lock.unlock();
    publishOnce();
    reportLoopProgress();
    drainEvents();
    reportWriteTiming();
    drainTiming();
    lock.lock();
    next += period;
    stop_signal_.wait_until(lock, next, [this] { return stop_requested_; });
  }
}

void StatusPublisher::stopAndPublishFinal(double ack_timeout_s) {
  {
    std::lock_guard<std::mutex> lock(stop_mutex_);
    stop_requested_ = true;
  }
  stop_signal_.notify_all();
  if (thread_.joinable()) thread_.join();
  publishOnce();
  drainEvents();
  reportWriteTiming(/*last_account=*/true);
  drainTiming();
  if (timing_csv_.is_open()) timing_csv_.flush();
  const auto result = writer_->wait_for_acknowledgments(dds::toDuration(ack_timeout_s));
  if (result != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    spdlog::warn("the final status was not acknowledged by every reliable reader within {} s", ack_timeout_s);
  }
}

void StatusPublisher::logCondition(std::size_t chain, const cdik_msgs::msg::dds_::ChainStatus_& status) {
  // Once per episode (and once when it ends): the status thread sees every episode, each lasts 0.25 s or more.
  if (chain >= logged_conditions_.size()) return;
  LoggedCondition& logged = logged_conditions_[chain];
  if (status.condition() == logged.condition && status.condition_episodes() == logged.episodes) return;
  if (status.condition() == "blocked") {
    spdlog::warn("chain '{}' blocked: {} holds it, the tool is {:.3f} m from its target", status.chain(),
                 status.blocking_pair(), status.position_error_m());
  } else if (status.condition() == "out of reach") {
    if (status.beyond_reach_m() > 0.0) {
      spdlog::warn(
          "chain '{}': target out of reach ({:.3f} m beyond what the chain can reach); stopping at the "
          "reachable boundary",
          status.chain(), status.beyond_reach_m());
    } else {
      spdlog::warn(
          "chain '{}': target out of reach (no joint motion brings the tool closer, {:.3f} m away); "
          "stopping there",
          status.chain(), status.position_error_m());
    }
  } else if (!logged.condition.empty() && logged.condition != "tracking") {
    spdlog::info("chain '{}' follows its target again (after: {})", status.chain(), logged.condition);
  }
  logged.condition = status.condition();
  logged.episodes = status.condition_episodes();
}

std::string StatusPublisher::pairText(int pair, int body_a) const {
  if (pair >= 0 && pair < static_cast<int>(model_.pairs.size())) {
    const core::CollisionPair& p = model_.pairs[static_cast<std::size_t>(pair)];
    const std::string& a = model_.robot_bodies[static_cast<std::size_t>(p.body_a)].name;
    const std::string& b = p.kind == core::PairKind::kObstacle
                               ? model_.obstacles[static_cast<std::size_t>(p.body_b)].name
                               : model_.robot_bodies[static_cast<std::size_t>(p.body_b)].name;
    return a + " - " + b;
  }
  if (body_a >= 0 && body_a < static_cast<int>(model_.robot_bodies.size())) {
    return model_.robot_bodies[static_cast<std::size_t>(body_a)].name + " - octomap";
  }
  return "";  // a lower bound: nothing within the report range
}

void StatusPublisher::publishOnce() {
  ControlLoop* loop = loop_.load(std::memory_order_acquire);
  const std::int64_t now = realtimeNs();
  status_.header().stamp().sec(static_cast<std::int32_t>(now / kNanosPerSecond));
  status_.header().stamp().nanosec(static_cast<std::uint32_t>(now % kNanosPerSecond));
  status_.header().frame_id(scene_frame_);
  status_.deadline_miss_count(counters_.pose_deadline_misses ? counters_.pose_deadline_misses() : 0);
  status_.command_deadline_miss_count(counters_.command_deadline_misses ? counters_.command_deadline_misses() : 0);
  status_.rejected_input_count(rejections_.count());
  RejectionRecord rejection;
  if (rejections_.last(rejection)) {
    status_.last_rejected_input(rejection.input);
    status_.last_rejection_reason(rejection.reason);
  }
  if (loop == nullptr) {
    status_.state(static_cast<std::uint8_t>(NodeState::kStarting));
    std::lock_guard<std::mutex> lock(phase_mutex_);
    status_.hold_reason(startup_phase_);
    status_.map_age_s(-1.0);
  } else {
    loop->snapshots().update();
    const LoopSnapshot& snapshot = loop->snapshots().front();
    status_.state(static_cast<std::uint8_t>(snapshot.state));
    for (int c = 0; c < snapshot.chain_count && c < static_cast<int>(status_.chains().size()); ++c) {
      const ChainSnapshot& chain = snapshot.chains[static_cast<std::size_t>(c)];
      cdik_msgs::msg::dds_::ChainStatus_& out = status_.chains()[static_cast<std::size_t>(c)];
      out.min_distance(chain.report.min_distance);
      out.closest_pair(pairText(chain.report.closest_pair, chain.report.closest_body_a));
      out.constraints_active(chain.report.constraints_active);
      out.contact_count(static_cast<std::uint32_t>(chain.report.contact_count));
      out.pgs_iterations(static_cast<std::uint32_t>(snapshot.pgs_iterations));
      out.pgs_residual(snapshot.pgs_residual);
      out.min_self_distance(chain.report.min_self_distance);
      out.closest_self_pair(pairText(chain.report.closest_self_pair, -1));
      out.target_valid(chain.target_valid);
      out.position_error_m(chain.position_error_m);
      out.orientation_error_rad(chain.orientation_error_rad);
      out.condition(core::toString(chain.report.condition));
      out.blocking_pair(chain.report.condition == core::TrackingCondition::kBlocked
                            ? pairText(chain.report.blocking_pair, chain.report.blocking_body)
                            : std::string());
      out.beyond_reach_m(chain.report.beyond_reach);
      out.condition_episodes(chain.report.condition_episodes);
      logCondition(static_cast<std::size_t>(c), out);
    }
    status_.ik_time_us(snapshot.ik_time_us);
    status_.cds_time_us(snapshot.cds_time_us);
    status_.cycle_time_us(snapshot.cycle_time_us);
    status_.publish_time_us(snapshot.publish_time_us);
    status_.cycle_count(snapshot.cycle);
    status_.overrun_count(snapshot.overruns);
    status_.map_age_s(snapshot.map_age_s);
    status_.map_version(snapshot.map_version);
    status_.map_stale(snapshot.map_stale);
    status_.map_write_to_use_ms(snapshot.map_write_to_use_ms);
    status_.step_status(core::toString(snapshot.step_status));
    std::string hold = toString(snapshot.hold_reason);
    if (snapshot.hold_reason == HoldReason::kPoseTimeout) {
      char text[64];
      std::snprintf(text, sizeof(text), " (%g ms)", snapshot.hold_timeout_s * 1e3);
      hold += text;
    }
    status_.hold_reason(hold);
    status_.parameter_change(snapshot.config_change.change);
    status_.parameter_received_cycle(snapshot.config_change.received_cycle);
    status_.parameter_adopted_cycle(snapshot.config_adopted_cycle);
    status_.parameter_adoption_delay_us(snapshot.config_adoption_delay_us);
    status_.wakeup_jitter_p99_us(loop->wakeupLateness().percentile(0.99));
    status_.wakeup_jitter_max_us(loop->wakeupLateness().max());
  }
  if (!writer_->write(&status_)) spdlog::warn("/cdik/status: write() failed");

  // Deadline misses of the operator's poses, summarised at most once a second.
  const std::uint64_t misses = status_.deadline_miss_count();
  const std::int64_t mono = monotonicNs();
  if (misses != pose_deadline_misses_logged_ && mono - deadline_log_ns_ > kNanosPerSecond) {
    spdlog::warn("operator pose deadline missed {} times so far ({} since the last report)", misses,
                 misses - pose_deadline_misses_logged_);
    pose_deadline_misses_logged_ = misses;
    deadline_log_ns_ = mono;
  }
}

void StatusPublisher::reportWriteTiming(bool last_account) {
  if (!counters_.command_write_timing) return;
  const CommandWriteTiming timing = counters_.command_write_timing();
  if (timing.slow_gaps == slow_write_gaps_logged_) return;
  // The first at once, then at most once a second (they come in bursts under host load).
  const std::int64_t now = monotonicNs();
  if (!last_account && slow_write_gaps_logged_ != 0 && now - slow_write_log_ns_ < kNanosPerSecond) return;
  spdlog::warn(
      "command writes (cdik-cmd-write): {} write-to-write gap(s) over the offered deadline so far; longest gap "
      "{:.2f} ms, longest write() {:.2f} ms, longest hand-over from the loop {:.2f} ms; the last: gap {:.2f} ms = "
      "loop interval {:.2f} ms + this delay {:.2f} ms (hand-over {:.2f} + write() {:.2f}) - previous delay {:.2f} ms",
      timing.slow_gaps, timing.longest_gap_s * 1e3, timing.longest_write_s * 1e3, timing.longest_handover_s * 1e3,
      timing.last_slow_gap_s * 1e3, timing.last_slow_loop_interval_s * 1e3,
      (timing.last_slow_handover_s + timing.last_slow_write_s) * 1e3, timing.last_slow_handover_s * 1e3,
      timing.last_slow_write_s * 1e3, timing.last_slow_previous_delay_s * 1e3);
  slow_write_gaps_logged_ = timing.slow_gaps;
  slow_write_log_ns_ = now;
}

void StatusPublisher::drainEvents() {
  ControlLoop* loop = loop_.load(std::memory_order_acquire);
  if (loop == nullptr) return;
  LoopEvent event;
  const double period_us = nsToMicros(loop->periodNs());
  while (loop->events().pop(event)) {
    switch (event.kind) {
      case LoopEvent::Kind::kStarted:
        spdlog::info("loop running, period {:.0f} us", period_us);
        break;
      case LoopEvent::Kind::kStateChange:
        spdlog::info("cycle {}: state {} -> {}{}{}", event.cycle, toString(static_cast<NodeState>(event.from)),
                     toString(static_cast<NodeState>(event.to)), event.hold_reason != 0 ? ": " : "",
                     toString(static_cast<HoldReason>(event.hold_reason)));
        break;
      case LoopEvent::Kind::kOverrun:
        spdlog::warn(
            "cycle {}: overrun, {:.0f} us wall / {:.0f} us CPU against a {:.0f} us period, woke {:.0f} us "
            "late: {}",
            event.cycle, event.compute_us, event.cpu_us, period_us, event.lateness_us,
            event.cpu_us > period_us ? "cdik's own compute" : "host stall (preempted or blocked)");
        break;
      case LoopEvent::Kind::kLateWakeup: {
        // Under host load these come in bursts: the first at once, then a count once a second.
        const std::int64_t now = monotonicNs();
        ++late_wakeups_logged_;
        if (now - late_wakeup_log_ns_ > kNanosPerSecond) {
          spdlog::warn("cycle {}: woke {:.0f} us late (host stall, not cdik's compute); {} late wake-ups so far",
                       event.cycle, event.lateness_us, late_wakeups_logged_);
          late_wakeup_log_ns_ = now;
        }
        break;
      }
      case LoopEvent::Kind::kStepStatusChange: {
        // PGS hitting its cap flickers cycle to cycle: the first change at once, then a count once a second.
        const std::int64_t now = monotonicNs();
        ++step_changes_;
        if (now - step_change_log_ns_ > kNanosPerSecond) {
          spdlog::info("cycle {}: motion core {} -> {} ({} changes so far)", event.cycle,
                       core::toString(static_cast<core::StepStatus>(event.from)),
                       core::toString(static_cast<core::StepStatus>(event.to)), step_changes_);
          step_change_log_ns_ = now;
        }
        break;
      }
      case LoopEvent::Kind::kConfigAdopted:
        // The figure behind "a change takes effect within 2 cycles of its receipt".
        spdlog::info(
            "cycle {}: new controller parameters in use (change {}, received during cycle {}: adopted {} cycle(s), "
            "{:.0f} us after its receipt)",
            event.cycle, event.change, event.received_cycle, event.cycle - event.received_cycle, event.delay_us);
        break;
      case LoopEvent::Kind::kMapInUse:
        // One line per map (10 Hz at most from a perception stack): the soak benchmark reads these.
        spdlog::info(
            "cycle {}: obstacle map {} in use, {:.1f} ms after its write (header.stamp), {:.1f} ms after "
            "its receipt",
            event.cycle, event.map_version, event.map_write_to_use_ms, event.map_receive_to_use_ms);
        break;
      case LoopEvent::Kind::kMapStale:
        spdlog::warn("cycle {}: obstacle map {} is stale ({:.2f} s old > obstacle_timeout): {}", event.cycle,
                     event.map_version, event.map_age_s, event.to != 0 ? "holding" : "still avoiding it");
        break;
      case LoopEvent::Kind::kMapFresh:
        spdlog::info("cycle {}: obstacle map {} is fresh again", event.cycle, event.map_version);
        break;
    }
  }
}

void StatusPublisher::drainTiming() {
  ControlLoop* loop = loop_.load(std::memory_order_acquire);
  if (loop == nullptr) return;
  TimingRecord record;
  while (loop->timing().pop(record)) {
    if (!timing_csv_.is_open()) continue;
    char line[256];
    std::snprintf(line, sizeof(line), "%llu,%.6f,%.1f,%.1f,%.1f,%.1f,%.1f,%s,%s,%s,%.9f\n",
                  static_cast<unsigned long long>(record.cycle), nsToSeconds(record.wake_ns), record.lateness_us,
                  record.step_us, record.publish_us, record.cycle_us, record.cpu_us, triggerName(record.trigger),
                  toString(static_cast<NodeState>(record.state)),
                  core::toString(static_cast<core::StepStatus>(record.step_status)),
                  nsToSeconds(record.command_stamp_ns));
    timing_csv_ << line;
  }
  if (timing_csv_.is_open()) timing_csv_.flush();
}

}  // namespace cdik::node
