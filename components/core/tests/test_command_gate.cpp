// The command gate of step() (issue 12, point 3): what it refuses, and the deceleration it commands instead.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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
  const double dt = config.loopPeriod();
  const JointModel& joint = f.model.chains[0].joints[1];
  const int n = f.model.total_dof;
  SceneVector q = defaultPosture(f.model), qd = SceneVector::Zero(n), qdd = SceneVector::Zero(n);
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kNone);
  q[1] = joint.position_max;
  qd[1] = -joint.velocity_max * config.velocity_scaling;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kNone);
  q[1] = joint.position_max + 1e-6;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kOutsideLimits);
  q[1] = joint.position_max;
  qd[1] *= 1.001;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kOutsideLimits);
  qd[1] = 0.0;
  // std::clamp passes NaN: a NaN position must be caught here, not by the limits.
  q[3] = std::nan("");
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kNotFinite);
  q[3] = 0.0;
  qdd[5] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, q, qd, qdd), CommandProblem::kNotFinite);
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd, SceneVector::Zero(3), qd, SceneVector::Zero(n)),
            CommandProblem::kNotFinite);
  qdd[5] = 0.0;
  // The acceleration: the velocity change the command asks of the state, at the limit and just over it, and
  // the acceleration it states.
  const double change = joint.acceleration_max * config.acceleration_scaling * dt;
  SceneVector qd_state = qd;
  qd_state[1] = qd[1] - change;
  qdd[1] = change / dt;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd_state, q, qd, qdd), CommandProblem::kNone);
  qd_state[1] = qd[1] - 1.001 * change;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd_state, q, qd, qdd), CommandProblem::kOutsideLimits);
  qd_state[1] = qd[1];
  qdd[1] = 1.001 * change / dt;
  EXPECT_EQ(commandProblem(f.model, config, dt, q, qd_state, q, qd, qdd), CommandProblem::kOutsideLimits);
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
    EXPECT_EQ(commandProblem(f.model, config, dt, q_last, qd_last, q, qd, qdd), CommandProblem::kNone);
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
  // The broken solve predicts rest (finite), but its contact rows are NaN, and so is the safety projection's
  // command that tries to keep them.
  expectDeceleration(f, broken, f.scene.scene.config, StepStatus::kCommandNotFinite);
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

TEST(CommandGateInjected, AJointTooFastAtItsPositionLimitStopsThereAndSaysSo) {
  // In free space (no target: holding), a state with the shoulder pan 0.1 mrad short of its limit at 1 rad/s:
  // stopping at the limit asks 125 rad/s^2 of a joint limited to 12. The limit row comes first (never a command
  // past the limit), reported as exceeding the acceleration limits.
  Pressing f;
  f.input.targets[0].valid = false;
  f.run(f.scene.model, f.scene.scene.config, 2);
  const JointModel& joint = f.scene.model.chains[0].joints[0];
  f.input.q[0] = joint.position_max - 1e-4;
  f.input.qd[0] = 1.0;
  EXPECT_EQ(step(f.scene.model, f.scene.scene.config, f.ws, f.input, f.output), StepStatus::kAccelerationExceeded);
  EXPECT_GT(f.ws.limit_row_count, 0);
  EXPECT_LE(f.output.q_command[0], joint.position_max);
  EXPECT_GE(f.output.q_command[0], f.input.q[0]);
  EXPECT_LE(std::abs(f.output.qd_command[0]), joint.velocity_max);
}

}  // namespace injected

/// The commands' velocity changes against the acceleration limits, measured from consecutive commands.
double worstAccelerationRatio(const SceneModel& model, const ControllerConfig& config, const SceneVector& qd_before,
                              const SceneVector& qd_after) {
  double ratio = 0.0;
  for (int j = 0; j < model.total_dof; ++j) {
    const double limit =
        model.chains[0].joints[static_cast<std::size_t>(j)].acceleration_max * config.acceleration_scaling;
    ratio = std::max(ratio, std::abs(qd_after[j] - qd_before[j]) / (config.loopPeriod() * limit));
  }
  return ratio;
}

TEST(CommandGate, PressingAndSlidingStaysWithinTheAccelerationLimitsOrSaysSo) {
  // An operator who drives the tool into the box's face and along it at 5 cm/s. At the full acceleration
  // limits the safety projection keeps both the contacts and the limits (measured from consecutive commands);
  // at a third of them the contacts sometimes ask more, and then every such cycle says so
  // (kAccelerationExceeded). The contacts' bound holds in every cycle, the gate refuses nothing.
  for (const double scaling : {1.0, 0.3}) {
    injected::Pressing f;
    ControllerConfig config = f.scene.scene.config;
    config.acceleration_scaling = scaling;
    int refused = 0, exceeded = 0, silently_over = 0, projected = 0;
    double worst = 0.0;
    const auto cycle = [&](const Eigen::Vector3d& target_step, bool count) {
      const SceneVector qd_before = f.input.qd;
      f.input.targets[0].X_ST.translation() += target_step;
      const StepStatus status = step(f.scene.model, config, f.ws, f.input, f.output);
      f.input.q = f.output.q_command;
      f.input.qd = f.output.qd_command;
      if (!count) return;
      const double ratio = worstAccelerationRatio(f.scene.model, config, qd_before, f.output.qd_command);
      refused += status == StepStatus::kCommandOutsideLimits || status == StepStatus::kCommandClosesContact ||
                 status == StepStatus::kCommandNotFinite;
      exceeded += status == StepStatus::kAccelerationExceeded;
      silently_over += ratio > 1.0 + 1e-9 && status != StepStatus::kAccelerationExceeded;
      projected += f.ws.box_rows > 0;
      worst = std::max(worst, ratio);
      EXPECT_EQ(contactBoundProblem(config, f.ws.J_N, f.ws.row_violation, f.ws.contact_count, f.output.qd_command),
                CommandProblem::kNone);
    };
    // The fixture's own start (from the default posture to 3 cm in front of the face) is not the operator's.
    for (int k = 0; k < 400; ++k) cycle(Eigen::Vector3d::Zero(), false);
    // At 5 cm/s: 6 cm towards the face, to 3 cm into it, then along it.
    for (int k = 0; k < 150; ++k) cycle(Eigen::Vector3d(0.0, -0.0004, 0.0), true);
    for (int k = 0; k < 300; ++k) cycle(Eigen::Vector3d(0.0004, 0.0, 0.0), true);
    EXPECT_EQ(refused, 0) << "scaling " << scaling;
    EXPECT_EQ(silently_over, 0) << "scaling " << scaling;
    if (scaling == 1.0) {
      EXPECT_EQ(exceeded, 0);
      EXPECT_LE(worst, 1.0 + 1e-9);
    } else {
      EXPECT_GT(projected, 0) << "at a third of the limits some joint's box should bind";
    }
    std::printf("acceleration scaling %.1f: %d of 450 cycles exceeded the limits to keep the clearance, worst %.2f x\n",
                scaling, exceeded, worst);
  }
}

TEST(CommandGate, AContactTheAccelerationLimitsCannotKeepComesFirst) {
  // The tool 3 cm in front of the box's face, driven at it at 1 m/s: the Baumgarte bound allows 0.1 m/s of
  // closing there, and no joint acceleration within the limits removes 0.9 m/s in one 8 ms cycle. The
  // clearance comes first, reported; the velocity and position limits still hold.
  injected::Pressing f;
  f.run(f.scene.model, f.scene.scene.config, 400);
  const ChainJacobian& J = f.ws.J_tool[0];
  const Eigen::Matrix<double, 3, Eigen::Dynamic> J_v = J.topRows<3>();
  const Eigen::VectorXd qd_towards = J_v.completeOrthogonalDecomposition().solve(Eigen::Vector3d(0.0, -1.0, 0.0));
  f.input.qd = qd_towards;
  const ControllerConfig& config = f.scene.scene.config;
  EXPECT_EQ(step(f.scene.model, config, f.ws, f.input, f.output), StepStatus::kAccelerationExceeded);
  EXPECT_GT(f.output.contact_count, 0);
  EXPECT_EQ(contactBoundProblem(config, f.ws.J_N, f.ws.row_violation, f.ws.contact_count, f.output.qd_command),
            CommandProblem::kNone);
  const double dt = config.loopPeriod();
  EXPECT_EQ(commandProblem(f.scene.model, config, dt, f.input.q, f.input.qd, f.output.q_command, f.output.qd_command,
                           f.output.qdd_command, false),
            CommandProblem::kNone);
  EXPECT_EQ(commandProblem(f.scene.model, config, dt, f.input.q, f.input.qd, f.output.q_command, f.output.qd_command,
                           f.output.qdd_command),
            CommandProblem::kOutsideLimits)
      << "the command should exceed the acceleration limits";
  EXPECT_STREQ(
      toString(StepStatus::kAccelerationExceeded),
      "acceleration limits exceeded to keep the clearance or a joint limit (closing faster than they can stop)");
}

}  // namespace
}  // namespace cdik::core
