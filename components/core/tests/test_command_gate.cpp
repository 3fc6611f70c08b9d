// The command gate of step() (issue 12, point 3): what it refuses, and the deceleration it commands instead.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdik/core/command_gate.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

using testing::defaultPosture;
using testing::LoadedScene;
using testing::loadScene;

TEST(CommandGate, RefusesNonFiniteAndOutOfLimitCommandsAndAcceptsTheLimitsThemselves) {
  const LoadedScene f = loadScene("ur10e_box");
  const ControllerConfig& config = f.scene.config;
  const JointModel& joint = f.model.chains[0].joints[1];
  const int n = f.model.total_dof;
  SceneVector q = defaultPosture(f.model), qd = SceneVector::Zero(n), qdd = SceneVector::Zero(n);
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kNone);
  q[1] = joint.position_max;
  qd[1] = -joint.velocity_max * config.velocity_scaling;
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kNone);
  q[1] = joint.position_max + 1e-6;
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kOutsideLimits);
  q[1] = joint.position_max;
  qd[1] *= 1.001;
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kOutsideLimits);
  qd[1] = 0.0;
  // std::clamp passes NaN: a NaN position must be caught here, not by the limits.
  q[3] = std::nan("");
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kNotFinite);
  q[3] = 0.0;
  qdd[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kNotFinite);
  EXPECT_EQ(commandProblem(f.model, config, SceneVector::Zero(3), qd, SceneVector::Zero(n)),
            CommandProblem::kNotFinite);
}

TEST(CommandGate, DecelerationSlowsEveryJointAtItsLimitWithoutAJump) {
  const LoadedScene f = loadScene("ur10e_box");
  ControllerConfig config = f.scene.config;
  config.acceleration_scaling = 0.5;
  const double dt = config.loopPeriod();
  const int n = f.model.total_dof;
  SceneVector q_last = defaultPosture(f.model), qd_last(n);
  for (int j = 0; j < n; ++j) qd_last[j] = (j % 2 ? 1.0 : -1.0) * 0.8;
  SceneVector q(n), qd(n), qdd(n);
  int cycles = 0;
  while (qd_last.cwiseAbs().maxCoeff() > 0.0 && cycles < 10000) {
    decelerationCommand(f.model, config, dt, q_last, qd_last, q, qd, qdd);
    for (int j = 0; j < n; ++j) {
      const JointModel& joint = f.model.chains[0].joints[static_cast<std::size_t>(j)];
      EXPECT_LE(std::abs(qd[j]), std::abs(qd_last[j]));                                   // slower
      EXPECT_LE(std::abs(qdd[j]), joint.acceleration_max * 0.5 * (1 + 1e-12));            // within the limit
      EXPECT_NEAR(q[j], q_last[j] + dt * qd[j], 1e-12);                                   // no jump
      EXPECT_TRUE(qd[j] == 0.0 || std::signbit(qd[j]) == std::signbit(qd_last[j])) << j;  // never reverses
    }
    EXPECT_EQ(commandProblem(f.model, config, q, qd, qdd), CommandProblem::kNone);
    q_last = q;
    qd_last = qd;
    ++cycles;
  }
  EXPECT_GT(cycles, 1);
  EXPECT_LT(cycles, 10000) << "at rest";
}

TEST(CommandGate, StepWithANonFiniteStateDeceleratesFromTheLastCommandNeverTo0Rad) {
  const LoadedScene f = loadScene("ur10e_box");
  const ControllerConfig& config = f.scene.config;
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  // A few cycles towards a target 10 cm away: the arm moves.
  ASSERT_EQ(step(f.model, config, ws, input, output), StepStatus::kOk);
  input.targets[0].valid = true;
  input.targets[0].X_ST = output.X_ST_command[0];
  input.targets[0].X_ST.translation() += Eigen::Vector3d(0.1, 0.0, 0.0);
  for (int k = 0; k < 20; ++k) {
    step(f.model, config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
  }
  const SceneVector q_last = output.q_command, qd_last = output.qd_command;
  ASSERT_GT(qd_last.norm(), 1e-3) << "the arm should be moving";
  // The state goes bad (a joint reading NaN): the command continues from the last one and slows down.
  input.q[2] = std::nan("");
  EXPECT_EQ(step(f.model, config, ws, input, output), StepStatus::kInvalidInput);
  const double dt = config.loopPeriod();
  EXPECT_TRUE(output.q_command.allFinite());
  EXPECT_NEAR(output.q_command[2], q_last[2] + dt * output.qd_command[2], 1e-12) << "not 0 rad, not a jump";
  EXPECT_GT(std::abs(q_last[2]), 0.5) << "the test needs a joint far from 0 rad";
  EXPECT_LE(output.qd_command.cwiseAbs().maxCoeff(), qd_last.cwiseAbs().maxCoeff());
  // Still bad: it keeps decelerating to rest from there.
  for (int k = 0; k < 200; ++k) step(f.model, config, ws, input, output);
  EXPECT_EQ(output.qd_command.norm(), 0.0);
  EXPECT_TRUE(output.q_command.allFinite());
}

// Injected failures (issue 12, point 3): each ends in a deceleration from the last good command, with its reason.
namespace injected {

/// ur10e_box with the tool pressing 3 cm into the box's front face: contacts in every cycle once there.
struct Pressing {
  LoadedScene scene = loadScene("ur10e_box");
  Workspace ws{scene.model};
  StepInput input;
  StepOutput output;

  Pressing() {
    input.targets[0].valid = true;
    input.targets[0].X_ST.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    input.targets[0].X_ST.translation() = Eigen::Vector3d(0.05, -0.65, 0.05);
    input.q = defaultPosture(scene.model);
    input.qd = SceneVector::Zero(scene.model.total_dof);
  }
  /// Runs `cycles` cycles from the current state, the state following the command; the target slides along x
  /// by `slide` m a cycle.
  void run(const SceneModel& model, const ControllerConfig& config, int cycles, double slide = 0.0) {
    for (int k = 0; k < cycles; ++k) {
      input.targets[0].X_ST.translation().x() += slide;
      step(model, config, ws, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
    }
  }
  /// The tool at the face, pushed 3 cm into it and sliding along it at 5 cm/s: contacts active, arm moving.
  void pressIntoTheBox() {
    run(scene.model, scene.scene.config, 400);  // 3 cm in front of the face
    input.targets[0].X_ST.translation().y() = -0.71;
    run(scene.model, scene.scene.config, 150, 0.0004);
    ASSERT_GT(output.contact_count, 0);
    ASSERT_TRUE(output.chains[0].constraints_active);
    ASSERT_GT(output.qd_command.cwiseAbs().maxCoeff(), 1e-3) << "the arm must be moving for a deceleration";
  }
};

/// One cycle of `model`/`config` from the pressing state: the command must be the deceleration from the last
/// good one, and the status `expected`.
void expectDeceleration(Pressing& f, const SceneModel& model, const ControllerConfig& config, StepStatus expected) {
  const SceneVector q_last = f.output.q_command;
  const SceneVector qd_last = f.output.qd_command;
  const StepStatus status = step(model, config, f.ws, f.input, f.output);
  EXPECT_EQ(status, expected) << toString(status);
  SceneVector q(model.total_dof), qd(model.total_dof), qdd(model.total_dof);
  decelerationCommand(model, config, config.loopPeriod(), q_last, qd_last, q, qd, qdd);
  EXPECT_TRUE(f.output.q_command.isApprox(q, 1e-12)) << f.output.q_command.transpose() << "\nvs " << q.transpose();
  EXPECT_TRUE(f.output.qd_command.isApprox(qd, 1e-12));
  EXPECT_TRUE(f.output.q_command.allFinite() && f.output.qd_command.allFinite());
}

TEST(CommandGateInjected, NonFiniteObstacleGeometryDecelerates) {
  Pressing f;
  f.pressIntoTheBox();
  f.ws.X_S_obstacle_geometry[0].translation().x() = std::numeric_limits<double>::quiet_NaN();  // the box
  expectDeceleration(f, f.scene.model, f.scene.scene.config, StepStatus::kCommandClosesContact);
}

TEST(CommandGateInjected, DegenerateJacobianDecelerates) {
  Pressing f;
  f.pressIntoTheBox();
  SceneModel broken = f.scene.model;
  broken.chains[0].joints[2].axis_J = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  // The broken solve predicts rest (finite), but its contact rows are NaN: the bound cannot be shown to hold.
  expectDeceleration(f, broken, f.scene.scene.config, StepStatus::kCommandClosesContact);
}

TEST(CommandGateInjected, PgsIterationCapDecelerates) {
  Pressing f;
  f.pressIntoTheBox();
  ControllerConfig capped = f.scene.scene.config;
  capped.pgs_max_iterations = 0;  // the cap hit before the first sweep (one sweep and the exact refinement solve it)
  // No warm start either (the last cycle's multipliers would already solve this one): PGS returns 0.
  std::fill(f.ws.lambda_by_pair.begin(), f.ws.lambda_by_pair.end(), 0.0);
  expectDeceleration(f, f.scene.model, capped, StepStatus::kCommandClosesContact);
}

}  // namespace injected

}  // namespace
}  // namespace cdik::core
