// The loop's safety behaviour on the real motion core, with a synthetic clock: tracking, the hold after one
// missed deadline (hold_timeout) and the resume, the final zero-velocity command, runtime config adoption,
// stale joint states, the obstacle seam (a stale map with on_stale: hold) and the target's velocity (the lead).
#include <gtest/gtest.h>

#include "loop_test_support.hpp"

namespace cdik::node {
namespace {

using testing::LoopFixture;
using testing::ur10eBox;

constexpr std::int64_t kPeriod = 8'000'000;  // ns
constexpr std::int64_t kStart = 1'000'000'000'000LL;

TEST(ControlLoop, StartsWithoutTargetsHolding) {
  LoopFixture f;
  f.loop.runCycle(kStart, CycleTrigger::kTimer, kStart);
  EXPECT_EQ(f.snapshot().state, NodeState::kStarting);
  EXPECT_EQ(f.snapshot().hold_reason, HoldReason::kNoPoseYet);
  EXPECT_EQ(f.sink.count, 1);
  // The start state (an IK on the box surface) is inside the clearance: holding still lets the constrained
  // dynamics push the links out, slowly; no target drives the arm.
  EXPECT_LT(f.sink.last_qd.cwiseAbs().maxCoeff(), 0.5);
}

TEST(ControlLoop, TracksHoldsAfterOneDeadlineAndResumes) {
  LoopFixture f;
  const auto& path = ur10eBox().path;
  std::int64_t now = kStart;
  // Track the first 2 s of the path (it moves after a 1 s dwell).
  for (int k = 0; k < 250; ++k, now += kPeriod) {
    f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now - 1'000'000);
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
    ASSERT_EQ(f.snapshot().state, NodeState::kTracking) << "cycle " << k;
  }
  EXPECT_TRUE(f.snapshot().chains[0].target_valid);
  EXPECT_GT(f.sink.last_qd.cwiseAbs().maxCoeff(), 1e-3) << "the arm should be moving";

  // The operator stops. Within hold_timeout (12 ms) the last pose still counts; after it, hold.
  const std::int64_t last_pose = now - kPeriod - 1'000'000;
  f.loop.runCycle(now, CycleTrigger::kTimer, now);  // 9 ms old
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  now += kPeriod;
  f.loop.runCycle(now, CycleTrigger::kTimer, now);  // 17 ms old
  EXPECT_EQ(f.snapshot().state, NodeState::kHolding);
  EXPECT_EQ(f.snapshot().hold_reason, HoldReason::kPoseTimeout);
  EXPECT_FALSE(f.snapshot().chains[0].target_valid);
  (void)last_pose;

  // Holding decelerates to rest (the core's optimal controller), and stays there.
  for (int k = 0; k < 60; ++k) {
    now += kPeriod;
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
  }
  // (what remains is the slow push-out of links still inside the clearance of the box they track)
  EXPECT_LT(f.sink.last_qd.cwiseAbs().maxCoeff(), 1e-4);
  const core::SceneVector q_held = f.sink.last_q;
  now += kPeriod;
  f.loop.runCycle(now, CycleTrigger::kTimer, now);
  EXPECT_LT((f.sink.last_q - q_held).cwiseAbs().maxCoeff(), 1e-6);

  // A fresh pose: tracking again.
  f.poseArrives(path[400].X_ST, now);
  now += kPeriod;
  f.loop.runCycle(now, CycleTrigger::kTimer, now);
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  EXPECT_GT(f.sink.last_qd.cwiseAbs().maxCoeff(), 1e-6);
}

/// The last command of a loop after 50 cycles of a pose moving at 10 cm/s (0.8 mm a cycle) up from the path's
/// start, its samples stamped `stamp_step_ns` apart by their publisher, arriving 1 ms before each cycle or, with
/// `jittered_arrival`, 0-3 ms before it.
core::SceneVector commandAfterARamp(double target_lead, std::int64_t stamp_step_ns, bool jittered_arrival) {
  core::ControllerConfig config = ur10eBox().scene.config;
  config.target_lead = target_lead;
  LoopFixture f({}, nullptr, &config);
  std::int64_t now = kStart;
  for (int k = 0; k < 50; ++k, now += kPeriod) {
    Eigen::Isometry3d X_ST = ur10eBox().path.front().X_ST;
    X_ST.translation().z() += 0.0008 * k;
    const std::int64_t early = jittered_arrival ? (k * 7 % 4) * 1'000'000 : 1'000'000;
    f.poseArrives(X_ST, now - early, kStart + k * stamp_step_ns);
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
  }
  return f.sink.last_q;
}

TEST(ControlLoop, TheTargetVelocityComesFromThePosesStamps) {
  const core::SceneVector led = commandAfterARamp(0.008, kPeriod, false);
  const core::SceneVector not_led = commandAfterARamp(0.0, kPeriod, false);
  EXPECT_GT((led - not_led).norm(), 1e-5) << "the lead should move the command on";
  // By the stamps, not by the arrivals: the same velocity, bit for bit, whatever the network did.
  EXPECT_EQ(commandAfterARamp(0.008, kPeriod, true), led);
  // Stamps further apart than kMaxTargetSampleInterval (a paused or reconnected operator) give no velocity.
  EXPECT_EQ(commandAfterARamp(0.008, 60'000'000, false), not_led);
}

TEST(ControlLoop, FinalCommandHasZeroVelocityAtTheLastPosition) {
  LoopFixture f;
  const auto& path = ur10eBox().path;
  std::int64_t now = kStart;
  for (int k = 0; k < 200; ++k, now += kPeriod) {
    f.poseArrives(path[static_cast<std::size_t>(k)].X_ST, now);
    f.loop.runCycle(now, CycleTrigger::kTimer, now);
  }
  const core::SceneVector q_last = f.sink.last_q;
  f.loop.publishFinalCommand();
  EXPECT_EQ(f.sink.last_qd.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(f.sink.last_q, q_last);
  EXPECT_EQ(f.snapshot().state, NodeState::kStopped);
}

TEST(ControlLoop, AdoptsANewConfigAtTheNextCycle) {
  LoopFixture f;
  core::ControllerConfig longer = f.mailbox.accepted();
  longer.hold_timeout = 0.05;
  ASSERT_EQ(f.mailbox.request(longer), "");
  f.poseArrives(ur10eBox().path.front().X_ST, kStart);
  f.loop.runCycle(kStart + secondsToNs(0.03), CycleTrigger::kTimer, 0);  // 30 ms old, under the new 50 ms
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  EXPECT_DOUBLE_EQ(f.snapshot().hold_timeout_s, 0.05);
  LoopEvent event;
  bool adopted = false;
  while (f.loop.events().pop(event)) adopted = adopted || event.kind == LoopEvent::Kind::kConfigAdopted;
  EXPECT_TRUE(adopted);
  // Received before the first cycle: adopted by it, and the snapshot says so (-> /cdik/status).
  EXPECT_EQ(f.snapshot().config_change.change, 1u);
  EXPECT_EQ(f.snapshot().config_change.received_cycle, 0u);
  EXPECT_EQ(f.snapshot().config_adopted_cycle, 1u);
  EXPECT_GE(f.snapshot().config_adoption_delay_us, 0.0);

  // A change received between cycles 3 and 4 is in use from cycle 4: the next cycle boundary.
  f.loop.runCycle(kStart + secondsToNs(0.038), CycleTrigger::kTimer, 0);
  f.loop.runCycle(kStart + secondsToNs(0.046), CycleTrigger::kTimer, 0);
  core::ControllerConfig wider = f.mailbox.accepted();
  wider.clearance = 0.03;
  ASSERT_EQ(f.mailbox.request(wider), "");
  f.loop.runCycle(kStart + secondsToNs(0.054), CycleTrigger::kTimer, 0);
  EXPECT_EQ(f.snapshot().config_change.change, 2u);
  EXPECT_EQ(f.snapshot().config_change.received_cycle, 3u);
  EXPECT_EQ(f.snapshot().config_adopted_cycle, 4u);
}

TEST(ControlLoop, StaleJointStatesAreAFaultThatHolds) {
  ControlLoop::Settings settings;
  settings.state_source = StateSource::kJointStates;
  settings.state_timeout_s = 0.1;
  LoopFixture f(settings);
  f.poseArrives(ur10eBox().path.front().X_ST, kStart);
  f.loop.runCycle(kStart, CycleTrigger::kTimer, kStart);
  EXPECT_EQ(f.snapshot().state, NodeState::kFault);
  EXPECT_EQ(f.snapshot().hold_reason, HoldReason::kJointStatesStale);
  // A complete, fresh measured state: tracking from it.
  f.inputs.joint_state.publishWith([&](JointStateSample& state) {
    state.q = ur10eBox().q_start;
    state.qd = core::SceneVector::Zero(ur10eBox().model.total_dof);
    state.has_velocity = true;
    state.complete = true;
    state.oldest_update_ns = kStart;
  });
  f.poseArrives(ur10eBox().path.front().X_ST, kStart + kPeriod);
  f.loop.runCycle(kStart + kPeriod, CycleTrigger::kTimer, kStart + kPeriod);
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  // It ages past state.timeout: fault again.
  f.poseArrives(ur10eBox().path.front().X_ST, kStart + secondsToNs(0.2));
  f.loop.runCycle(kStart + secondsToNs(0.2), CycleTrigger::kTimer, 0);
  EXPECT_EQ(f.snapshot().state, NodeState::kFault);
}

/// A source with no obstacles, for testing how the loop treats a snapshot's age.
class EmptySource final : public core::DynamicObstacleSource {
 public:
  int closestObstacles(const fcl::CollisionGeometryd&, const fcl::Transform3d&, const Eigen::Vector3d&, double,
                       double max_distance, core::ObstacleHit*, int, double& nearest) const noexcept override {
    nearest = max_distance + 1.0;
    return 0;
  }
};

/// A provider holding one snapshot that arrived at `received_ns`: ages and staleness as a pipeline reports them.
class FixedProvider final : public ObstacleProvider {
 public:
  ObstacleView acquire(std::int64_t now_ns, double obstacle_timeout_s) noexcept override {
    ObstacleView view;
    view.source = source;
    view.version = 1;
    view.map_age_s = nsToSeconds(now_ns - received_ns);
    view.stale = obstacle_timeout_s > 0.0 && view.map_age_s > obstacle_timeout_s;
    return view;
  }
  const core::DynamicObstacleSource* source = nullptr;
  std::int64_t received_ns = 0;
};

TEST(ControlLoop, AStaleMapHoldsWhenConfiguredTo) {
  EmptySource source;
  FixedProvider provider;
  provider.source = &source;
  provider.received_ns = kStart;
  ControlLoop::Settings settings;
  settings.on_stale = StaleMapPolicy::kHold;
  LoopFixture f(settings, &provider);
  f.poseArrives(ur10eBox().path.front().X_ST, kStart + secondsToNs(0.5));
  f.loop.runCycle(kStart + secondsToNs(0.5), CycleTrigger::kTimer, 0);
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  EXPECT_NEAR(f.snapshot().map_age_s, 0.5, 1e-9);
  // obstacle_timeout is 1 s by default.
  f.poseArrives(ur10eBox().path.front().X_ST, kStart + secondsToNs(1.5));
  f.loop.runCycle(kStart + secondsToNs(1.5), CycleTrigger::kTimer, 0);
  EXPECT_EQ(f.snapshot().state, NodeState::kHolding);
  EXPECT_EQ(f.snapshot().hold_reason, HoldReason::kMapStale);
}

TEST(ControlLoop, AStaleMapIsKeptByDefault) {
  EmptySource source;
  FixedProvider provider;
  provider.source = &source;
  provider.received_ns = kStart;
  LoopFixture f(ControlLoop::Settings{}, &provider);
  f.poseArrives(ur10eBox().path.front().X_ST, kStart + secondsToNs(5.0));
  f.loop.runCycle(kStart + secondsToNs(5.0), CycleTrigger::kTimer, 0);
  EXPECT_EQ(f.snapshot().state, NodeState::kTracking);
  EXPECT_NEAR(f.snapshot().map_age_s, 5.0, 1e-9);
}

}  // namespace
}  // namespace cdik::node
