// Joint limits inside the constrained dynamics (issue 12, point 4): a joint limit and an obstacle in conflict.
// The arm starts 5 mm from ur10e_box's box (inside the 10 mm clearance) with its target 3 cm inside the box, so
// that the collision correction must push it out; the joint that correction moves most is then given a limit
// just past where it stands. Clamping after the LCP (the old way) takes that joint's share of the correction back
// and predicts a state deep inside the clearance; with the limit a row of the LCP, the other joints take it over.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/motion_core.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

struct PressedState {
  SceneVector q;
  std::array<ChainTarget, kMaxChains> targets{};
};

/// A start 5 mm from the box's front face (y = -0.68), and a target 3 cm inside the box.
PressedState pressIntoTheBox(const SceneModel& model, const ControllerConfig& config) {
  PressedState state;
  state.targets[0].valid = true;
  state.targets[0].X_ST.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  state.targets[0].X_ST.translation() = Eigen::Vector3d(0.0, -0.675, 0.05);
  std::string why;
  const auto start = findCollisionFreeIk(model, config, state.targets, {}, why);
  EXPECT_TRUE(start) << why;
  state.q = start ? start->q : testing::defaultPosture(model);
  state.targets[0].X_ST.translation().y() -= 0.03;
  return state;
}

/// The smallest of C + J_N (q' - q) over the contact rows: the linearised clearance margin that q' keeps
/// (eq. 2 with beta = 1 asks for >= 0).
double worstPredictedMargin(const Workspace& ws, const SceneVector& q, const SceneVector& q_next) {
  double worst = std::numeric_limits<double>::infinity();
  for (int k = 0; k < ws.contact_count; ++k) {
    const Contact& contact = ws.contacts[static_cast<std::size_t>(k)];
    worst = std::min(worst, contact.distance - contact.clearance + ws.J_N.row(k).dot(q_next - q));
  }
  return worst;
}

TEST(JointLimitRows, ALimitAndAnObstacleInConflictAreResolvedTogether) {
  const testing::LoadedScene loaded = testing::loadScene("ur10e_box");
  const ControllerConfig& config = loaded.scene.config;
  ASSERT_EQ(config.baumgarte_beta, 1.0);
  const PressedState pressed = pressIntoTheBox(loaded.model, config);
  StepInput input;
  input.q = pressed.q;
  input.qd = SceneVector::Zero(loaded.model.total_dof);
  input.targets = pressed.targets;
  StepOutput free_output;
  Workspace free_ws(loaded.model);
  step(loaded.model, config, free_ws, input, free_output);
  ASSERT_GT(free_output.contact_count, 0);
  ASSERT_LT(free_output.chains[0].min_distance, config.clearance) << "the start must be inside the clearance";
  // The joint whose motion out of the clearance is largest: it moves beyond q in the correction's direction.
  int joint = -1;
  double best = 1e-3;
  for (int j = 0; j < loaded.model.total_dof; ++j) {
    const double motion = free_output.q_predicted[j] - input.q[j];
    const double correction = free_output.q_predicted[j] - free_output.q_clik[j];
    if (motion * correction > 0.0 && std::abs(motion) > best) {
      best = std::abs(motion);
      joint = j;
    }
  }
  ASSERT_GE(joint, 0) << "no joint moves out of the clearance by more than 1 mrad";
  const double direction = free_output.q_predicted[joint] > input.q[joint] ? 1.0 : -1.0;

  SceneModel limited = loaded.model;
  JointModel& blocked = limited.chains[0].joints[static_cast<std::size_t>(joint)];
  if (direction > 0.0) {
    blocked.position_max = input.q[joint] + 1e-3;
  } else {
    blocked.position_min = input.q[joint] - 1e-3;
  }
  Workspace ws(limited);
  StepOutput output;
  step(limited, config, ws, input, output);
  ASSERT_GT(ws.limit_row_count, 0) << "the joint must be within a horizon of its new limit";
  // The prediction keeps the limit ...
  EXPECT_LE(output.q_predicted[joint], blocked.position_max + 1e-9);
  EXPECT_GE(output.q_predicted[joint], blocked.position_min - 1e-9);
  // ... and the clearance: far better than the free prediction with that joint clamped (the old way: -5.9 mm
  // here), and to the PGS tolerance (1e-3 in eta, 4e-5 m over T = 0.2 s; -0.04 mm here).
  SceneVector clamped = free_output.q_predicted;
  clamped[joint] = std::clamp(clamped[joint], blocked.position_min, blocked.position_max);
  const double old_way = worstPredictedMargin(free_ws, input.q, clamped);
  const double new_way = worstPredictedMargin(ws, input.q, output.q_predicted);
  RecordProperty("worst_predicted_margin_um_clamped", static_cast<int>(old_way * 1e6));
  RecordProperty("worst_predicted_margin_um_rows", static_cast<int>(new_way * 1e6));
  EXPECT_GT(new_way, old_way + 2e-3) << "clamped after the LCP: " << old_way << " m, as a row: " << new_way << " m";
  EXPECT_GT(new_way, -1e-4);
  std::printf("worst predicted margin: %.3f mm with the limit clamped after the LCP, %.3f mm as a row\n", old_way * 1e3,
              new_way * 1e3);

  // Over many cycles the arm keeps both: the limit throughout, and the clearance once recovered.
  double settled = std::numeric_limits<double>::infinity();
  for (int cycle = 0; cycle < 300; ++cycle) {
    step(limited, config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    EXPECT_LE(output.q_command[joint], blocked.position_max + 1e-9) << cycle;
    EXPECT_GE(output.q_command[joint], blocked.position_min - 1e-9) << cycle;
    if (cycle >= 150) settled = std::min(settled, output.chains[0].min_distance);
  }
  EXPECT_GE(settled, config.clearance - 5e-4);
}

}  // namespace
}  // namespace cdik::core
