#pragma once
// The real-time loop: one motion-core step() per cycle at the loop period (absolute-time clock_nanosleep),
// or on each arriving operator pose with the timer as watchdog. Each cycle: adopt a new controller config,
// take the latest targets / joint state / obstacle snapshot from their wait-free slots, decide hold, step,
// write the joint command, and leave a snapshot, events and a timing record for the status thread.
// Nothing in a cycle allocates, locks, logs or throws (tests/control_loop_allocation_test.cpp checks it);
// the command write goes through CommandSink (the DDS writer, command_writer.hpp).
//
// Safety: a chain whose newest pose is older than hold_timeout gets no target (it decelerates to rest);
// with no fresh pose on any chain, stale joint states or (on_stale: hold) a stale map the whole scene holds
// (StepInput::hold: the core decelerates every chain, still collision-safe) until fresh inputs arrive.

#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <cstdint>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/target_motion.hpp"
#include "cdik/node/config_mailbox.hpp"
#include "cdik/node/event_ring.hpp"
#include "cdik/node/joint_state_validation.hpp"
#include "cdik/node/latency_histogram.hpp"
#include "cdik/node/latest_value_slot.hpp"
#include "cdik/node/loop_wakeup.hpp"
#include "cdik/node/node_config.hpp"
#include "cdik/node/obstacle_seam.hpp"

namespace cdik::node {

/// cdik_msgs/Status state values.
enum class NodeState : std::uint8_t { kStarting = 0, kTracking = 1, kHolding = 2, kFault = 3, kStopped = 4 };
const char* toString(NodeState state);

enum class HoldReason : std::uint8_t { kNone = 0, kNoPoseYet, kPoseTimeout, kJointStatesStale, kMapStale };
const char* toString(HoldReason reason);

/// An accepted operator target, as the pose intake leaves it for the loop.
struct TargetSample {
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();  ///< tool target in the scene frame
  std::int64_t received_ns = 0;                            ///< monotonic ns when the intake accepted it
  std::int64_t stamp_ns = 0;                               ///< its header.stamp, realtime ns
  std::uint64_t sequence = 0;                              ///< accepted poses of this chain so far
};

/// Where the loop's inputs arrive. Owned by the node; intakes publish, the loop is the one consumer.
struct LoopInputs {
  std::array<SharedLatestValueSlot<TargetSample>, core::kMaxChains> targets;
  SharedLatestValueSlot<JointStateSample> joint_state;
  LoopWakeup wakeup;  ///< notified on every accepted pose (used by loop.trigger: pose)
};

/// The loop's output port. Implementations must not throw, and should not allocate or block.
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  /// q in rad (m), qd in rad/s (m/s), scene joint order. False when the write failed.
  virtual bool publishCommand(const core::SceneVector& q, const core::SceneVector& qd,
                              std::int64_t stamp_realtime_ns) noexcept = 0;
};

struct ChainSnapshot {
  core::ChainReport report;
  bool target_valid = false;
  double position_error_m = 0.0;       ///< |p_target - p_tool(q_command)|, scene frame
  double orientation_error_rad = 0.0;  ///< angle of R_target^T R_tool(q_command)
};

/// What the status thread reads about the last cycle.
struct LoopSnapshot {
  NodeState state = NodeState::kStarting;
  HoldReason hold_reason = HoldReason::kNoPoseYet;
  core::StepStatus step_status = core::StepStatus::kOk;
  std::uint64_t cycle = 0;
  std::uint64_t overruns = 0;          ///< cycles longer (wall time) than the period
  std::uint64_t compute_overruns = 0;  ///< of those, cycles whose CPU time alone exceeded the period (cdik's own)
  std::uint64_t late_wakeups = 0;      ///< timer / watchdog wake-ups later than the late-wake-up threshold
  std::uint64_t skipped_periods = 0;   ///< timer periods skipped after an overrun or a stall
  std::uint64_t publish_failures = 0;
  double ik_time_us = 0.0;
  double cds_time_us = 0.0;
  double step_time_us = 0.0;
  double cycle_time_us = 0.0;    ///< wake-up to end of the command write
  double publish_time_us = 0.0;  ///< the command write alone
  int pgs_iterations = 0;
  double pgs_residual = 0.0;
  int chain_count = 0;
  std::array<ChainSnapshot, core::kMaxChains> chains{};
  double map_age_s = -1.0;            ///< -1: no map in use
  std::uint64_t map_version = 0;      ///< the dynamic map in use (ObstacleView::version; 0: none)
  bool map_stale = false;             ///< it is older than obstacle_timeout
  double map_write_to_use_ms = -1.0;  ///< its header.stamp (write) to the first cycle using it; -1: unknown
  double hold_timeout_s = 0.0;        ///< the hold_timeout in force (for the hold reason text)
  /// The last adopted parameter change (ConfigMailbox): its number (0: the start-up config), the cycle under
  /// way when it was received, the cycle that first ran with it, and its receipt to its adoption in us.
  ConfigChangeStamp config_change;
  std::uint64_t config_adopted_cycle = 0;
  double config_adoption_delay_us = 0.0;
  std::int64_t time_realtime_ns = 0;
};

struct LoopEvent {
  enum class Kind : std::uint8_t {
    kStarted,
    kStateChange,
    kOverrun,
    kLateWakeup,
    kStepStatusChange,
    kConfigAdopted,
    kMapInUse,  ///< the first cycle using a new dynamic map (map_version, map_*_ms)
    kMapStale,  ///< the map in use turned stale (map_age_s)
    kMapFresh,  ///< a fresh map replaced a stale one
  };
  Kind kind = Kind::kStarted;
  std::uint64_t cycle = 0;
  std::uint8_t from = 0;  ///< state / step status before (kStateChange, kStepStatusChange)
  std::uint8_t to = 0;    ///< kMapStale: 1 when the loop holds because of it
  std::uint8_t hold_reason = 0;
  double compute_us = 0.0;             ///< kOverrun: the cycle's wall time
  double cpu_us = 0.0;                 ///< kOverrun: the cycle's CPU time (wall >> CPU: preempted or blocked)
  double lateness_us = 0.0;            ///< kLateWakeup / kOverrun: how late the cycle woke
  std::uint64_t map_version = 0;       ///< kMapInUse, kMapStale, kMapFresh
  double map_write_to_use_ms = -1.0;   ///< kMapInUse: from the map's header.stamp (its write); -1: unknown
  double map_receive_to_use_ms = 0.0;  ///< kMapInUse: from when the node took it from DDS
  double map_age_s = 0.0;              ///< kMapStale: its age
  std::uint64_t change = 0;            ///< kConfigAdopted: the change's number (ConfigChangeStamp)
  std::uint64_t received_cycle = 0;    ///< kConfigAdopted: the cycle under way when it was received
  double delay_us = 0.0;               ///< kConfigAdopted: its receipt to its adoption, us
};

/// A contact of one cycle as the visual topics draw it (core::Contact's geometry; scene frame S).
struct VisualContact {
  int pair = -1;           ///< SceneModel::pairs index, -1: a dynamic obstacle (an OctoMap box)
  int body_a = -1;         ///< robot body
  int body_b = -1;         ///< robot body of a self pair, else -1
  double distance = 0.0;   ///< signed, m
  double clearance = 0.0;  ///< rho_0 of the pair, m
  Eigen::Vector3d p_SoA_S = Eigen::Vector3d::Zero();  ///< nearest point on body a, m
  Eigen::Vector3d p_SoB_S = Eigen::Vector3d::Zero();  ///< nearest point on b, m
};

/// What the visual topics show of one cycle (visual_publisher.hpp). The loop fills one only when the visual
/// thread asked for it (requestVisualSnapshot), so a node without visual topics copies nothing.
struct VisualSnapshot {
  std::uint64_t cycle = 0;
  std::int64_t command_stamp_ns = 0;  ///< the header.stamp of that cycle's joint command (realtime ns)
  core::SceneVector q_command;        ///< rad (m), scene joint order
  int chain_count = 0;
  std::array<bool, core::kMaxChains> has_target{};
  std::array<Eigen::Isometry3d, core::kMaxChains> X_ST_target{};   ///< the operator's target, in S
  std::array<Eigen::Isometry3d, core::kMaxChains> X_ST_command{};  ///< the tool at q_command, in S
  std::array<double, core::kMaxChains> min_distance{};             ///< m, ChainReport::min_distance
  int contact_count = 0;
  std::array<VisualContact, core::kMaxContacts> contacts{};
};

/// One cycle of the timing log.
struct TimingRecord {
  std::uint64_t cycle = 0;
  std::int64_t wake_ns = 0;           ///< monotonic
  std::int64_t command_stamp_ns = 0;  ///< header.stamp of the command written (realtime): matches the listener's
  double lateness_us = 0.0;           ///< wake-up - scheduled (timer), - pose arrival (pose), - deadline (watchdog)
  double step_us = 0.0;
  double publish_us = 0.0;
  double cycle_us = 0.0;
  double cpu_us = 0.0;       ///< CPU time of the cycle (CLOCK_THREAD_CPUTIME_ID)
  std::uint8_t trigger = 0;  ///< CycleTrigger
  std::uint8_t state = 0;
  std::uint8_t step_status = 0;
};

enum class CycleTrigger : std::uint8_t { kTimer = 0, kPose = 1, kWatchdog = 2 };

class ControlLoop {
 public:
  struct Settings {
    LoopTrigger trigger = LoopTrigger::kTimer;
    StateSource state_source = StateSource::kInternal;
    double state_timeout_s = 0.1;
    StaleMapPolicy on_stale = StaleMapPolicy::kKeep;
    CommandStamp command_stamp = CommandStamp::kCycle;
    double deadline_allowance_s = 0.004;     ///< the pose watchdog fires one period + this after the last cycle
    double late_wakeup_threshold_s = 0.001;  ///< a wake-up later than this is logged as a host stall
    double busy_wait_s = 0.0;                ///< busy-poll this long before each expected wake-up (loop.busy_wait)
  };

  ControlLoop(const core::SceneModel& model, const Settings& settings, ConfigMailbox& config, LoopInputs& inputs,
              ObstacleProvider& obstacles, CommandSink& commands, const core::SceneVector& q_start);

  /// The loop thread's body: cycles until `stop` (then wake it with requestWake()), then writes the final
  /// zero-velocity command at the last commanded position and leaves a STOPPED snapshot.
  void run(const std::atomic<bool>& stop) noexcept;

  /// Makes a pose-triggered loop re-check `stop` now.
  void requestWake() noexcept { inputs_.wakeup.notify(); }

  /// One cycle at monotonic time `now_ns`; `scheduled_ns` is when it should have started (0: a pose trigger,
  /// measured from the pose's arrival). Public for tests; run() calls it.
  void runCycle(std::int64_t now_ns, CycleTrigger trigger, std::int64_t scheduled_ns) noexcept;

  /// The last command again with zero velocity.
  void publishFinalCommand() noexcept;

  LatestValueSlot<LoopSnapshot>& snapshots() noexcept { return snapshots_; }
  /// Visual thread: asks for the next cycle's VisualSnapshot (then visualSnapshots().update()).
  void requestVisualSnapshot() noexcept { visual_wanted_.store(true, std::memory_order_release); }
  LatestValueSlot<VisualSnapshot>& visualSnapshots() noexcept { return visual_snapshots_; }
  EventRing<LoopEvent, 256>& events() noexcept { return events_; }
  EventRing<TimingRecord, 4096>& timing() noexcept { return timing_; }
  const LatencyHistogram& wakeupLateness() const noexcept { return wakeup_lateness_; }
  std::int64_t periodNs() const noexcept { return period_ns_; }
  std::uint64_t cycles() const noexcept { return cycle_.load(std::memory_order_relaxed); }

 private:
  void runTimer(const std::atomic<bool>& stop) noexcept;
  void runPoseTriggered(const std::atomic<bool>& stop) noexcept;
  void noteOverrun(std::int64_t start_ns, std::int64_t end_ns, std::int64_t scheduled_ns) noexcept;
  /// The chain's target velocity, with its newest sample (zero until it has two).
  void updateTargetVelocity(std::size_t chain, const TargetSample& newest, core::ChainTarget& target) noexcept;
  void fillVisualSnapshot(std::uint64_t cycle, std::int64_t command_stamp_ns, int chain_count) noexcept;

  const core::SceneModel& model_;
  Settings settings_;
  ConfigMailbox& config_mailbox_;
  LoopInputs& inputs_;
  ObstacleProvider& obstacles_;
  CommandSink& commands_;

  core::ControllerConfig config_;
  std::int64_t period_ns_ = 0;
  core::Workspace workspace_;
  core::StepInput input_;
  core::StepOutput output_;
  core::SceneVector q_command_;
  core::SceneVector qd_command_;
  core::SceneVector qd_zero_;
  std::array<bool, core::kMaxChains> has_target_{};
  /// Per chain, the recent samples the loop has seen: the target's velocity comes from them, by their stamps
  /// (core/target_motion.hpp).
  std::array<core::TargetVelocityEstimator, core::kMaxChains> target_velocity_{};
  std::array<std::uint64_t, core::kMaxChains> seen_target_sequence_{};
  std::int64_t newest_target_stamp_ns_ = 0;

  std::atomic<std::uint64_t> cycle_{0};
  std::uint64_t overruns_ = 0;
  std::uint64_t compute_overruns_ = 0;
  std::uint64_t late_wakeups_ = 0;
  std::uint64_t skipped_periods_ = 0;
  std::int64_t last_cycle_cpu_ns_ = 0;
  std::uint64_t publish_failures_ = 0;
  NodeState state_ = NodeState::kStarting;
  core::StepStatus last_step_status_ = core::StepStatus::kOk;
  std::uint64_t map_version_ = 0;
  bool map_stale_ = false;
  double map_write_to_use_ms_ = -1.0;
  LoopSnapshot snapshot_;  // the producer's copy of the last snapshot

  LatestValueSlot<LoopSnapshot> snapshots_;
  std::atomic<bool> visual_wanted_{false};
  LatestValueSlot<VisualSnapshot> visual_snapshots_;
  EventRing<LoopEvent, 256> events_;
  EventRing<TimingRecord, 4096> timing_;
  LatencyHistogram wakeup_lateness_;
};

}  // namespace cdik::node
