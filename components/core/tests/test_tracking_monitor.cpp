// Honest edges (tracking_monitor.hpp): the condition state machine, the reach bound, and step() end to end on
// ur10e_box: a target 10 m away is reported at once and the arm comes to rest short of the stretched posture, a
// slab under the forearm blocks the arm and is named, a target inside the box (the tool's own contact) is neither.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>
#include <string>

#include "cdik/core/kinematics.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/core/tracking_monitor.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

constexpr double kDt = 0.008;
const int kEnterCycles = static_cast<int>(std::ceil(TrackingThresholds::kEnterTime / kDt));

ChainTrackingEvidence stalled(int holding_contact, bool tool_contact = false) {
  ChainTrackingEvidence evidence;
  evidence.tool_error = 0.2;
  evidence.asked_progress = 0.5;
  evidence.command_progress = 0.01;
  evidence.holding_contact = holding_contact;
  evidence.tool_contact = tool_contact;
  return evidence;
}

ChainTrackingEvidence following() {
  ChainTrackingEvidence evidence = stalled(-1);
  evidence.command_progress = 0.45;
  return evidence;
}

TEST(TrackingMonitor, AStallIsReportedAfterItsEnterTimeAndClearedAfterItsLeaveTime) {
  ChainTrackingState state;
  for (int k = 1; k < kEnterCycles; ++k) {
    EXPECT_EQ(updateTracking(stalled(3), kDt, state), TrackingCondition::kTracking) << "cycle " << k;
  }
  EXPECT_EQ(updateTracking(stalled(3), kDt, state), TrackingCondition::kBlocked);
  EXPECT_EQ(state.episodes, 1u);
  for (int k = 1; k < kEnterCycles; ++k) {
    EXPECT_EQ(updateTracking(following(), kDt, state), TrackingCondition::kBlocked) << "still, cycle " << k;
  }
  EXPECT_EQ(updateTracking(following(), kDt, state), TrackingCondition::kTracking);
  EXPECT_EQ(state.episodes, 1u) << "one episode";
}

TEST(TrackingMonitor, AFlickerIsNotAnEpisode) {
  ChainTrackingState state;
  for (int k = 0; k < 10 * kEnterCycles; ++k) {
    const bool stall = k % (kEnterCycles - 1) != 0;  // never kEnterCycles stalled cycles in a row
    EXPECT_EQ(updateTracking(stall ? stalled(0) : following(), kDt, state), TrackingCondition::kTracking);
  }
  EXPECT_EQ(state.episodes, 0u);
}

TEST(TrackingMonitor, WhichConditionAStallIs) {
  const auto after_enter = [](const ChainTrackingEvidence& evidence) {
    ChainTrackingState state;
    TrackingCondition condition = TrackingCondition::kTracking;
    for (int k = 0; k < kEnterCycles; ++k) condition = updateTracking(evidence, kDt, state);
    return condition;
  };
  EXPECT_EQ(after_enter(stalled(2)), TrackingCondition::kBlocked) << "a non-tool link's contact holds the chain";
  EXPECT_EQ(after_enter(stalled(2, true)), TrackingCondition::kBlocked) << "with the tool's contact too";
  EXPECT_EQ(after_enter(stalled(-1, true)), TrackingCondition::kTracking) << "only the tool's: at the clearance";
  EXPECT_EQ(after_enter(stalled(-1)), TrackingCondition::kOutOfReach) << "nothing holds it: the chain cannot";
  ChainTrackingEvidence small = stalled(2);
  small.tool_error = 0.5 * TrackingThresholds::kStallError;
  EXPECT_EQ(after_enter(small), TrackingCondition::kTracking) << "an error under kStallError is tracking";
  ChainTrackingEvidence nan = stalled(2);
  nan.command_progress = std::nan("");
  EXPECT_EQ(after_enter(nan), TrackingCondition::kBlocked) << "no measurable progress is no progress";
}

TEST(TrackingMonitor, BeyondTheReachBoundIsReportedAtOnce) {
  ChainTrackingState state;
  ChainTrackingEvidence evidence = following();
  evidence.beyond_reach = 8.5;
  EXPECT_EQ(updateTracking(evidence, kDt, state), TrackingCondition::kOutOfReach);
  EXPECT_EQ(state.episodes, 1u);
}

TEST(ChainReach, BoundsEveryPostureAndKeepsTheSafeReachInside) {
  const SceneModel model = testing::kinematicScene("ur10e");
  const ChainModel& chain = model.chains[0];
  const ChainReach reach = chainReach(chain);
  std::mt19937 rng(99);
  ChainKinematics kinematics;
  double farthest = 0.0;
  for (int sample = 0; sample < 20000; ++sample) {
    ChainVector q(chain.dof());
    for (int i = 0; i < chain.dof(); ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      q[i] = std::uniform_real_distribution<double>(joint.position_min, joint.position_max)(rng);
    }
    forwardKinematics(chain, q.data(), kinematics);
    farthest = std::max(farthest, (kinematics.X_ST.translation() - reach.p_SoJ0_S).norm());
  }
  EXPECT_LE(farthest, reach.bound + 1e-12);
  EXPECT_LT(reach.safe, farthest) << "the safe reach stays inside what the arm reaches";
  EXPECT_GT(reach.safe, 0.9 * farthest);
  // UR10e: 1.30 m reach from the shoulder (datasheet); the bound adds the offsets the arm never lines up.
  EXPECT_GT(farthest, 1.25);
  EXPECT_LT(reach.bound, 1.5);
}

double smallestSingularValue(const ChainModel& chain, const SceneVector& q) {
  ChainKinematics kinematics;
  forwardKinematics(chain, q.data() + chain.dof_offset, kinematics);
  ChainJacobian J;
  toolJacobian(chain, kinematics, J);
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(JJt).eigenvalues()(0)));
}

/// Runs `cycles` cycles towards `target`, feeding the command back as the state.
struct ClosedLoop {
  const SceneModel& model;
  const ControllerConfig& config;
  Workspace ws;
  StepInput input;
  StepOutput output;
  double worst_speed_ratio = 0.0;  ///< max |qd_i| / (limit_i * scaling)
  double smallest_sigma = 1e9;

  ClosedLoop(const SceneModel& m, const ControllerConfig& c) : model(m), config(c), ws(m) {
    input.q = testing::defaultPosture(model);
    input.qd = SceneVector::Zero(model.total_dof);
    sceneMinimumDistance(model, ws, input.q, 0.0);
  }
  Eigen::Isometry3d toolNow() const { return ws.kinematics[0].X_ST; }
  void go(const Eigen::Isometry3d& X_ST, int cycles) {
    input.targets[0].valid = true;
    input.targets[0].X_ST = X_ST;
    for (int k = 0; k < cycles; ++k) {
      step(model, config, ws, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
      const ChainModel& chain = model.chains[0];
      for (int i = 0; i < chain.dof(); ++i) {
        worst_speed_ratio = std::max(
            worst_speed_ratio, std::abs(output.qd_command[i]) /
                                   (chain.joints[static_cast<std::size_t>(i)].velocity_max * config.velocity_scaling));
      }
      smallest_sigma = std::min(smallest_sigma, smallestSingularValue(chain, output.q_command));
    }
  }
};

TEST(HonestEdges, ATargetTenMetresAwayIsReportedAndTheArmStopsShortOfTheStretchedPosture) {
  const testing::LoadedScene f = testing::loadScene("ur10e_box");
  for (const Eigen::Vector3d& direction : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0)}) {
    ClosedLoop run(f.model, f.scene.config);
    const Eigen::Isometry3d X_ST_start = run.toolNow();
    Eigen::Isometry3d far = X_ST_start;
    far.translation() = run.ws.reach[0].p_SoJ0_S + 10.0 * direction;
    run.go(far, 1);
    EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kOutOfReach) << "at once";
    EXPECT_NEAR(run.output.chains[0].beyond_reach, 10.0 - run.ws.reach[0].bound, 1e-9);
    run.go(far, 4 * 125);
    EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kOutOfReach);
    EXPECT_EQ(run.output.chains[0].condition_episodes, 1u);
    EXPECT_LT(run.output.qd_command.norm(), 1e-3) << "at rest after 4 s";
    const double radius = (run.output.X_ST_command[0].translation() - run.ws.reach[0].p_SoJ0_S).norm();
    EXPECT_GT(radius, 1.2) << "it went as far as it could";
    EXPECT_LE(run.worst_speed_ratio, 1.0 + 1e-9);
    // Before: the elbow ran at its limit into the stretched posture (sigma_min 0.0163) and back.
    EXPECT_GT(run.smallest_sigma, 0.02) << "direction " << direction.transpose();
    // Two cycles without a pose (a late operator sample) neither end the episode nor start another.
    run.input.targets[0].valid = false;
    for (int k = 0; k < 2; ++k) step(f.model, f.scene.config, run.ws, run.input, run.output);
    EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kOutOfReach);
    run.go(far, 10);
    EXPECT_EQ(run.output.chains[0].condition_episodes, 1u);
    // A reachable target again: the arm tracks it and the condition clears.
    run.go(X_ST_start, 3 * 125);
    EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kTracking);
    EXPECT_LT((run.output.X_ST_command[0].translation() - X_ST_start.translation()).norm(), 1e-3);
  }
}

/// ur10e_box with a slab 12 cm under the middle of the forearm, which the forearm meets when the tool goes down.
testing::LoadedScene sceneWithSlabUnderTheForearm() {
  testing::LoadedScene f = testing::loadScene("ur10e_box");
  ChainKinematics kinematics;
  forwardKinematics(f.model.chains[0], f.model.chains[0].default_posture.data(), kinematics);
  ObstacleSpec slab;
  slab.name = "slab";
  slab.shape.type = ShapeSpec::Type::kBox;
  slab.shape.box_size = Eigen::Vector3d(0.15, 0.15, 0.02);
  slab.X_SG.translation() = 0.5 * (kinematics.p_SoJo_S[2] + kinematics.p_SoJo_S[3]) - Eigen::Vector3d(0, 0, 0.12);
  f.scene.spec.obstacles.push_back(slab);
  f.model = buildScene(f.scene.spec);
  return f;
}

TEST(HonestEdges, AForearmHeldByAnObstacleIsReportedBlockedWithItsPair) {
  const testing::LoadedScene f = sceneWithSlabUnderTheForearm();
  ClosedLoop run(f.model, f.scene.config);
  const Eigen::Isometry3d X_ST_start = run.toolNow();
  Eigen::Isometry3d below = X_ST_start;
  below.translation().z() -= 0.25;
  int blocked_at = -1;
  for (int k = 0; k < 2 * 125 && blocked_at < 0; ++k) {
    run.go(below, 1);
    if (run.output.chains[0].condition == TrackingCondition::kBlocked) blocked_at = k;
  }
  ASSERT_GE(blocked_at, 0) << "not reported blocked in 2 s; tool error " << run.output.chains[0].tool_error;
  run.go(below, 2 * 125);
  const ChainReport& report = run.output.chains[0];
  EXPECT_EQ(report.condition, TrackingCondition::kBlocked);
  EXPECT_EQ(report.condition_episodes, 1u);
  ASSERT_GE(report.blocking_pair, 0);
  const CollisionPair& pair = f.model.pairs[static_cast<std::size_t>(report.blocking_pair)];
  EXPECT_EQ(f.model.robot_bodies[static_cast<std::size_t>(pair.body_a)].name, "arm/forearm_link");
  ASSERT_EQ(pair.kind, PairKind::kObstacle);
  EXPECT_EQ(f.model.obstacles[static_cast<std::size_t>(pair.body_b)].name, "slab");
  EXPECT_EQ(report.blocking_body, pair.body_a);
  EXPECT_GT(report.tool_error, 0.1);
  EXPECT_GT(report.min_distance, f.scene.config.clearance - 0.5e-3) << "blocked, still at the clearance";
  // The operator brings the target back: tracking again, one episode in all.
  run.go(X_ST_start, 3 * 125);
  EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kTracking);
  EXPECT_EQ(run.output.chains[0].condition_episodes, 1u);
}

TEST(HonestEdges, ATargetInsideTheBoxIsTrackingAtTheClearanceNotACondition) {
  const testing::LoadedScene f = testing::loadScene("ur10e_box");
  ClosedLoop run(f.model, f.scene.config);
  Eigen::Isometry3d inside = run.toolNow();
  inside.translation() = Eigen::Vector3d(0.1, -0.7, 0.1);  // in the 36 x 24 x 36 cm box at (0, -0.8, 0)
  run.go(inside, 4 * 125);
  EXPECT_EQ(run.output.chains[0].condition, TrackingCondition::kTracking);
  EXPECT_EQ(run.output.chains[0].condition_episodes, 0u);
  EXPECT_GT(run.output.chains[0].tool_error, TrackingThresholds::kStallError) << "the tool is held at the box";
}

}  // namespace
}  // namespace cdik::core
