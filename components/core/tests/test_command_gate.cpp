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

}  // namespace
}  // namespace cdik::core
