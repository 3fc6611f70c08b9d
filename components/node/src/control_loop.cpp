#include "cdik/node/control_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>

#include "cdik/node/clock.hpp"

namespace cdik::node {
namespace {

void sleepUntil(std::int64_t deadline_ns) noexcept {
  const timespec deadline = toTimespec(deadline_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR) {
  }
}

/// loop.busy_wait: sleeps to `busy_wait_ns` before `deadline_ns`, then busy-polls the clock to it, so that the
/// cycle starts on a CPU that was not idle.
void waitUntilTime(std::int64_t deadline_ns, std::int64_t busy_wait_ns) noexcept {
  if (busy_wait_ns <= 0) {
    sleepUntil(deadline_ns);
    return;
  }
  sleepUntil(deadline_ns - busy_wait_ns);
  while (monotonicNs() < deadline_ns) cpuRelax();
}

std::int64_t threadCpuNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosPerSecond + now.tv_nsec;
}

double rotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) noexcept {
  // angle of R_a^T R_b from its trace, clamped against rounding.
  const double cosine = std::clamp(((R_a.transpose() * R_b).trace() - 1.0) * 0.5, -1.0, 1.0);
  return std::acos(cosine);
}

}  // namespace

const char* toString(NodeState state) {
  switch (state) {
    case NodeState::kStarting:
      return "STARTING";
    case NodeState::kTracking:
      return "TRACKING";
    case NodeState::kHolding:
      return "HOLDING";
    case NodeState::kFault:
      return "FAULT";
    case NodeState::kStopped:
      return "STOPPED";
  }
  return "?";
}

const char* toString(HoldReason reason) {
  switch (reason) {
    case HoldReason::kNone:
      return "";
    case HoldReason::kNoPoseYet:
      return "no operator pose received yet";
    case HoldReason::kPoseTimeout:
      return "no operator pose within hold_timeout";
    case HoldReason::kJointStatesStale:
      return "joint states stale or incomplete (state.timeout)";
    case HoldReason::kMapStale:
      return "obstacle map stale (older than obstacle_timeout) or none yet";
  }
  return "?";
}

ControlLoop::ControlLoop(const core::SceneModel& model, const Settings& settings, ConfigMailbox& config,
                         LoopInputs& inputs, ObstacleProvider& obstacles, CommandSink& commands,
                         const core::SceneVector& q_start)
    : model_(model),
      settings_(settings),
      config_mailbox_(config),
      inputs_(inputs),
      obstacles_(obstacles),
      commands_(commands),
      config_(config.accepted()),
      period_ns_(secondsToNs(config_.loopPeriod())),
      workspace_(model) {
  q_command_ = q_start;
  qd_command_ = core::SceneVector::Zero(model.total_dof);
  qd_zero_ = core::SceneVector::Zero(model.total_dof);
  input_.q = q_command_;
  input_.qd = qd_command_;
  snapshot_.chain_count = static_cast<int>(model.chains.size());
  snapshot_.hold_timeout_s = config_.hold_timeout;
  snapshots_.publish(snapshot_);
}

void ControlLoop::run(const std::atomic<bool>& stop) noexcept {
  LoopEvent started;
  started.kind = LoopEvent::Kind::kStarted;
  events_.push(started);
  if (settings_.trigger == LoopTrigger::kTimer) {
    runTimer(stop);
  } else {
    runPoseTriggered(stop);
  }
  publishFinalCommand();
}

void ControlLoop::runTimer(const std::atomic<bool>& stop) noexcept {
  const std::int64_t busy_wait_ns = secondsToNs(settings_.busy_wait_s);
  std::int64_t scheduled = monotonicNs();
  while (!stop.load(std::memory_order_acquire)) {
    waitUntilTime(scheduled, busy_wait_ns);
    const std::int64_t start = monotonicNs();
    runCycle(start, CycleTrigger::kTimer, scheduled);
    const std::int64_t end = monotonicNs();
    if (end - start > period_ns_) noteOverrun(start, end, scheduled);
    scheduled += period_ns_;
    if (end > scheduled) {
      // Missed the next wake-up: skip to the next period boundary still ahead (never run cycles back to back
      // to catch up: the internal state is integrated one period per cycle).
      const auto skipped = static_cast<std::uint64_t>((end - scheduled) / period_ns_) + 1;
      skipped_periods_ += skipped;
      scheduled += static_cast<std::int64_t>(skipped) * period_ns_;
    }
  }
}

void ControlLoop::runPoseTriggered(const std::atomic<bool>& stop) noexcept {
  const std::int64_t allowance_ns = secondsToNs(settings_.deadline_allowance_s);
  const std::int64_t busy_wait_ns = secondsToNs(settings_.busy_wait_s);
  std::uint32_t seen = inputs_.wakeup.sequence();
  std::int64_t last_start = monotonicNs();
  std::int64_t last_pose_start = -1;  // start of the last pose-triggered cycle: the next pose is due a period later
  bool watchdog_running = false;      // no pose since the last watchdog cycle: keep the period until one arrives
  while (!stop.load(std::memory_order_acquire)) {
    const std::int64_t deadline = last_start + period_ns_ + (watchdog_running ? 0 : allowance_ns);
    bool woken = false;
    if (busy_wait_ns > 0 && last_pose_start >= 0) {
      // loop.busy_wait: sleep, busy-poll around the due time, sleep again. A pose that is not regular (its due
      // time already past) gets no busy-polling at all.
      const std::int64_t due = last_pose_start + period_ns_;
      woken = inputs_.wakeup.waitUntil(seen, std::min(due - busy_wait_ns, deadline)) ||
              inputs_.wakeup.spinUntil(seen, std::min(due + busy_wait_ns, deadline)) ||
              inputs_.wakeup.waitUntil(seen, deadline);
    } else {
      woken = inputs_.wakeup.waitUntil(seen, deadline);
    }
    seen = inputs_.wakeup.sequence();
    if (stop.load(std::memory_order_acquire)) break;
    std::int64_t start = monotonicNs();
    if (woken) {
      // Each cycle integrates one period: a burst of poses (after a stall) must not run cycles back to back.
      const std::int64_t earliest = last_start + period_ns_ / 2;
      if (start < earliest) {
        sleepUntil(earliest);
        start = monotonicNs();
      }
    }
    runCycle(start, woken ? CycleTrigger::kPose : CycleTrigger::kWatchdog, woken ? 0 : deadline);
    const std::int64_t end = monotonicNs();
    if (end - start > period_ns_) noteOverrun(start, end, woken ? start : deadline);
    last_start = start;
    if (woken) last_pose_start = start;
    watchdog_running = !woken;
  }
}

void ControlLoop::noteOverrun(std::int64_t start_ns, std::int64_t end_ns, std::int64_t scheduled_ns) noexcept {
  ++overruns_;
  LoopEvent event;
  event.kind = LoopEvent::Kind::kOverrun;
  event.cycle = cycle_.load(std::memory_order_relaxed);
  event.compute_us = nsToMicros(end_ns - start_ns);
  event.cpu_us = nsToMicros(last_cycle_cpu_ns_);
  event.lateness_us = nsToMicros(start_ns - scheduled_ns);
  // cdik's own overrun when the cycle's CPU time alone exceeds the period; otherwise the thread was preempted
  // or blocked (a host stall): the log line says which.
  if (last_cycle_cpu_ns_ > period_ns_) ++compute_overruns_;
  events_.push(event);
}

void ControlLoop::updateTargetVelocity(std::size_t chain, const TargetSample& newest,
                                       core::ChainTarget& target) noexcept {
  if (newest.sequence == seen_target_sequence_[chain]) return;  // the same sample: the same velocity
  seen_target_sequence_[chain] = newest.sequence;
  // By the publisher's stamps (when the operator's device sampled the pose), not by receipt: network and
  // scheduling jitter stay out of the velocity.
  target_velocity_[chain].add(newest.X_ST, newest.stamp_ns);
  target_velocity_[chain].velocity(config_.max_tool_speed, config_.max_tool_angular_speed, target.v_S, target.w_S);
}

void ControlLoop::runCycle(std::int64_t now_ns, CycleTrigger trigger, std::int64_t scheduled_ns) noexcept {
  const std::int64_t cpu_start = threadCpuNs();
  const std::uint64_t cycle = cycle_.load(std::memory_order_relaxed) + 1;

  ConfigChangeStamp change;
  if (config_mailbox_.adopt(config_, cycle, change)) {
    snapshot_.config_change = change;
    snapshot_.config_adopted_cycle = cycle;
    snapshot_.config_adoption_delay_us = nsToMicros(monotonicNs() - change.received_ns);
    LoopEvent event;
    event.kind = LoopEvent::Kind::kConfigAdopted;
    event.cycle = cycle;
    event.change = change.change;
    event.received_cycle = change.received_cycle;
    event.delay_us = snapshot_.config_adoption_delay_us;
    events_.push(event);
  }
  const std::int64_t hold_timeout_ns = secondsToNs(config_.hold_timeout);

  // Targets: the newest accepted pose of each chain, valid while younger than hold_timeout.
  const int chain_count = static_cast<int>(model_.chains.size());
  std::int64_t newest_received = 0;
  bool any_fresh = false;
  bool any_target = false;
  for (int c = 0; c < chain_count; ++c) {
    auto& slot = inputs_.targets[static_cast<std::size_t>(c)];
    if (slot.update()) has_target_[static_cast<std::size_t>(c)] = true;
    const TargetSample& target = slot.front();
    const bool has = has_target_[static_cast<std::size_t>(c)];
    const bool fresh = has && now_ns - target.received_ns <= hold_timeout_ns;
    core::ChainTarget& chain_target = input_.targets[static_cast<std::size_t>(c)];
    chain_target.X_ST = target.X_ST;
    chain_target.valid = fresh;
    updateTargetVelocity(static_cast<std::size_t>(c), target, chain_target);
    any_fresh = any_fresh || fresh;
    any_target = any_target || has;
    if (has) {
      newest_received = std::max(newest_received, target.received_ns);
      newest_target_stamp_ns_ = std::max(newest_target_stamp_ns_, target.stamp_ns);
    }
  }

  // State: measured or integrated.
  bool state_stale = false;
  if (settings_.state_source == StateSource::kJointStates) {
    inputs_.joint_state.update();
    const JointStateSample& measured = inputs_.joint_state.front();
    state_stale = !measured.complete || now_ns - measured.oldest_update_ns > secondsToNs(settings_.state_timeout_s);
    if (!state_stale) {
      input_.q = measured.q;
      input_.qd = measured.has_velocity ? measured.qd : qd_command_;
    } else {
      input_.q = q_command_;
      input_.qd = qd_command_;
    }
  } else {
    input_.q = q_command_;
    input_.qd = qd_command_;
  }

  // Obstacles: the snapshot for this cycle.
  const ObstacleView obstacles = obstacles_.acquire(now_ns, config_.obstacle_timeout);
  input_.dynamic_obstacles = obstacles.source;
  const double map_age_s = obstacles.map_age_s;
  const bool map_hold = obstacles.hold || (obstacles.stale && settings_.on_stale == StaleMapPolicy::kHold);
  if (obstacles.version != map_version_) {
    // The first cycle using this map: how long it took from its write (the publisher's header.stamp, the same
    // host's realtime clock) and from its receipt to being in use.
    map_version_ = obstacles.version;
    map_write_to_use_ms_ =
        obstacles.stamp_ns > 0 ? static_cast<double>(realtimeNs() - obstacles.stamp_ns) * 1e-6 : -1.0;
    LoopEvent event;
    event.kind = LoopEvent::Kind::kMapInUse;
    event.cycle = cycle;
    event.map_version = map_version_;
    event.map_write_to_use_ms = map_write_to_use_ms_;
    event.map_receive_to_use_ms = map_age_s * 1e3;
    events_.push(event);
  }
  if (obstacles.stale != map_stale_) {
    map_stale_ = obstacles.stale;
    LoopEvent event;
    event.kind = map_stale_ ? LoopEvent::Kind::kMapStale : LoopEvent::Kind::kMapFresh;
    event.cycle = cycle;
    event.map_version = map_version_;
    event.map_age_s = map_age_s;
    event.to = map_hold ? 1 : 0;  // what the loop does about it
    events_.push(event);
  }

  HoldReason hold_reason = HoldReason::kNone;
  if (state_stale) {
    hold_reason = HoldReason::kJointStatesStale;
  } else if (map_hold) {
    hold_reason = HoldReason::kMapStale;
  } else if (!any_fresh) {
    hold_reason = any_target ? HoldReason::kPoseTimeout : HoldReason::kNoPoseYet;
  }
  input_.hold = hold_reason != HoldReason::kNone;
  NodeState state = NodeState::kTracking;
  if (state_stale) {
    state = NodeState::kFault;
  } else if (!any_target) {
    state = NodeState::kStarting;
  } else if (input_.hold) {
    state = NodeState::kHolding;
  }

  const std::int64_t step_start = monotonicNs();
  const core::StepStatus step_status = core::step(model_, config_, workspace_, input_, output_);
  const std::int64_t step_end = monotonicNs();
  q_command_ = output_.q_command;
  qd_command_ = output_.qd_command;

  const std::int64_t stamp =
      settings_.command_stamp == CommandStamp::kTarget && any_target ? newest_target_stamp_ns_ : realtimeNs();
  const bool published = commands_.publishCommand(q_command_, qd_command_, stamp);
  const std::int64_t publish_end = monotonicNs();
  if (!published) ++publish_failures_;

  // Wake-up lateness: against the schedule (timer, watchdog) or the pose's arrival (pose trigger).
  const std::int64_t reference = scheduled_ns != 0 ? scheduled_ns : (newest_received != 0 ? newest_received : now_ns);
  const double lateness_us = nsToMicros(now_ns - reference);
  wakeup_lateness_.record(lateness_us);
  if (trigger != CycleTrigger::kPose && lateness_us > settings_.late_wakeup_threshold_s * 1e6) {
    ++late_wakeups_;
    LoopEvent event;
    event.kind = LoopEvent::Kind::kLateWakeup;
    event.cycle = cycle;
    event.lateness_us = lateness_us;
    events_.push(event);
  }

  if (state != state_) {
    LoopEvent event;
    event.kind = LoopEvent::Kind::kStateChange;
    event.cycle = cycle;
    event.from = static_cast<std::uint8_t>(state_);
    event.to = static_cast<std::uint8_t>(state);
    event.hold_reason = static_cast<std::uint8_t>(hold_reason);
    events_.push(event);
    state_ = state;
  }
  if (step_status != last_step_status_) {
    LoopEvent event;
    event.kind = LoopEvent::Kind::kStepStatusChange;
    event.cycle = cycle;
    event.from = static_cast<std::uint8_t>(last_step_status_);
    event.to = static_cast<std::uint8_t>(step_status);
    events_.push(event);
    last_step_status_ = step_status;
  }

  LoopSnapshot& snapshot = snapshot_;
  snapshot.state = state;
  snapshot.hold_reason = hold_reason;
  snapshot.step_status = step_status;
  snapshot.cycle = cycle;
  snapshot.overruns = overruns_;
  snapshot.compute_overruns = compute_overruns_;
  snapshot.late_wakeups = late_wakeups_;
  snapshot.skipped_periods = skipped_periods_;
  snapshot.publish_failures = publish_failures_;
  snapshot.ik_time_us = output_.ik_time_us;
  snapshot.cds_time_us = output_.cds_time_us;
  snapshot.step_time_us = nsToMicros(step_end - step_start);
  snapshot.cycle_time_us = nsToMicros(publish_end - now_ns);
  snapshot.publish_time_us = nsToMicros(publish_end - step_end);
  snapshot.pgs_iterations = output_.pgs.iterations;
  snapshot.pgs_residual = output_.pgs.residual;
  snapshot.chain_count = chain_count;
  for (int c = 0; c < chain_count; ++c) {
    const auto index = static_cast<std::size_t>(c);
    ChainSnapshot& chain = snapshot.chains[index];
    chain.report = output_.chains[index];
    chain.target_valid = input_.targets[index].valid;
    if (has_target_[index]) {
      const Eigen::Isometry3d& X_ST_target = input_.targets[index].X_ST;
      const Eigen::Isometry3d& X_ST_command = output_.X_ST_command[index];
      chain.position_error_m = (X_ST_target.translation() - X_ST_command.translation()).norm();
      chain.orientation_error_rad = rotationAngle(X_ST_target.linear(), X_ST_command.linear());
    } else {
      chain.position_error_m = 0.0;
      chain.orientation_error_rad = 0.0;
    }
  }
  snapshot.map_age_s = map_age_s;
  snapshot.map_version = map_version_;
  snapshot.map_stale = map_stale_;
  snapshot.map_write_to_use_ms = map_write_to_use_ms_;
  snapshot.hold_timeout_s = config_.hold_timeout;
  snapshot.time_realtime_ns = realtimeNs();
  snapshots_.publish(snapshot);
  if (visual_wanted_.load(std::memory_order_acquire)) fillVisualSnapshot(cycle, stamp, chain_count);

  TimingRecord record;
  record.cycle = cycle;
  record.wake_ns = now_ns;
  record.command_stamp_ns = stamp;
  record.lateness_us = lateness_us;
  record.step_us = snapshot.step_time_us;
  record.publish_us = snapshot.publish_time_us;
  record.cycle_us = snapshot.cycle_time_us;
  record.trigger = static_cast<std::uint8_t>(trigger);
  record.state = static_cast<std::uint8_t>(state);
  record.step_status = static_cast<std::uint8_t>(step_status);
  last_cycle_cpu_ns_ = threadCpuNs() - cpu_start;
  record.cpu_us = nsToMicros(last_cycle_cpu_ns_);
  timing_.push(record);

  cycle_.store(cycle, std::memory_order_relaxed);
}

void ControlLoop::publishFinalCommand() noexcept {
  commands_.publishCommand(q_command_, qd_zero_, realtimeNs());
  LoopSnapshot& snapshot = snapshot_;  // the last cycle's values, with the final state
  snapshot.state = NodeState::kStopped;
  snapshot.cycle = cycle_.load(std::memory_order_relaxed);
  snapshot.overruns = overruns_;
  snapshot.compute_overruns = compute_overruns_;
  snapshot.late_wakeups = late_wakeups_;
  snapshot.skipped_periods = skipped_periods_;
  snapshot.time_realtime_ns = realtimeNs();
  for (int c = 0; c < snapshot.chain_count; ++c) snapshot.chains[static_cast<std::size_t>(c)].target_valid = false;
  snapshots_.publish(snapshot);
}

void ControlLoop::fillVisualSnapshot(std::uint64_t cycle, std::int64_t command_stamp_ns, int chain_count) noexcept {
  visual_wanted_.store(false, std::memory_order_relaxed);
  VisualSnapshot& visual = visual_snapshots_.back();
  visual.cycle = cycle;
  visual.command_stamp_ns = command_stamp_ns;
  visual.q_command = q_command_;
  visual.chain_count = chain_count;
  for (int c = 0; c < chain_count; ++c) {
    const auto index = static_cast<std::size_t>(c);
    visual.has_target[index] = has_target_[index];
    visual.X_ST_target[index] = input_.targets[index].X_ST;
    visual.X_ST_command[index] = output_.X_ST_command[index];
    visual.min_distance[index] = output_.chains[index].min_distance;
  }
  visual.contact_count = workspace_.contact_count;
  for (int i = 0; i < workspace_.contact_count; ++i) {
    const core::Contact& contact = workspace_.contacts[static_cast<std::size_t>(i)];
    VisualContact& drawn = visual.contacts[static_cast<std::size_t>(i)];
    drawn.pair = contact.pair;
    drawn.body_a = contact.body_a;
    drawn.body_b = contact.body_b;
    drawn.distance = contact.distance;
    drawn.clearance = contact.clearance;
    drawn.p_SoA_S = contact.p_SoA_S;
    drawn.p_SoB_S = contact.p_SoB_S;
  }
  visual_snapshots_.publish();
}

}  // namespace cdik::node
