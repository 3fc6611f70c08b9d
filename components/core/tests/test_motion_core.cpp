// The control law end to end on the embedded scenes: clearance kept from random collision-free starts
// towards random targets, hold behaviour, bad input, and the pieces of step()'s report.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>

#include <random>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

using testing::defaultPosture;
using testing::LoadedScene;
using testing::loadScene;

/// Random targets around and inside the box: the controller must keep the clearance whatever is asked.
TEST(MotionCore, KeepsTheClearanceFromCollisionFreeStatesTowardsRandomTargets) {
  const LoadedScene f = loadScene("ur10e_box");
  ControllerConfig config = f.scene.config;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  double worst_obstacle_violation = 0.0, worst_self_violation = 0.0;
  long active_cycles = 0, cycles = 0;
  for (int episode = 0; episode < 24; ++episode) {
    config.clearance = 0.005 + 0.005 * (episode % 3);
    input.q = defaultPosture(f.model);
    input.qd = SceneVector::Zero(f.model.total_dof);
    ASSERT_GT(sceneMinimumDistance(f.model, ws, input.q, 1.0), config.clearance);
    for (int leg = 0; leg < 3; ++leg) {
      // A target pose near the box (possibly inside it), tool pointing roughly at the box.
      ChainTarget target;
      target.valid = true;
      target.X_ST.translation() = Eigen::Vector3d(0.3 * unit(rng), -0.8 + 0.25 * unit(rng), 0.3 * unit(rng));
      target.X_ST.linear() =
          (Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(0.6 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized()))
              .toRotationMatrix();
      input.targets[0] = target;
      for (int k = 0; k < 250; ++k) {
        step(f.model, config, ws, input, output);
        input.q = output.q_command;
        input.qd = output.qd_command;
        ++cycles;
        if (output.chains[0].constraints_active) ++active_cycles;
        worst_obstacle_violation = std::max(worst_obstacle_violation, config.clearance - output.chains[0].min_distance);
        worst_self_violation =
            std::max(worst_self_violation, config.self_clearance - output.chains[0].min_self_distance);
      }
    }
  }
  EXPECT_GT(active_cycles, cycles / 10) << "the targets must make the constraints work";
  EXPECT_LT(worst_obstacle_violation, 0.5e-3) << "obstacle clearance violated by " << worst_obstacle_violation << " m";
  EXPECT_LT(worst_self_violation, 0.5e-3) << "self clearance violated by " << worst_self_violation << " m";
}

TEST(MotionCore, HoldDeceleratesToRestAndStaysCollisionSafe) {
  const LoadedScene f = loadScene("ur10e_box");
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Constant(f.model.total_dof, 0.5);  // moving when the operator goes silent
  input.hold = true;
  double speed = input.qd.norm();
  for (int k = 0; k < 250; ++k) {
    step(f.model, f.scene.config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    EXPECT_LE(output.qd_command.norm(), speed + 1e-12) << "cycle " << k;
    speed = output.qd_command.norm();
  }
  EXPECT_LT(speed, 1e-3);
}

TEST(MotionCore, NonFiniteInputIsReportedAndNeverMovesTheRobot) {
  const LoadedScene f = loadScene("ur10e_box");
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  input.targets[0].valid = true;
  input.targets[0].X_ST.translation() = Eigen::Vector3d(std::nan(""), 0, 0);
  EXPECT_EQ(step(f.model, f.scene.config, ws, input, output), StepStatus::kInvalidInput);
  EXPECT_FALSE(output.chains[0].target_valid);
  EXPECT_TRUE(output.q_command.allFinite());
  EXPECT_LT((output.q_command - input.q).norm(), 1e-12);

  input.targets[0].valid = false;
  input.q[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(step(f.model, f.scene.config, ws, input, output), StepStatus::kInvalidInput);
  EXPECT_TRUE(output.q_command.allFinite());
  EXPECT_EQ(output.qd_command.norm(), 0.0);

  input.q = SceneVector::Zero(3);  // wrong size
  EXPECT_EQ(step(f.model, f.scene.config, ws, input, output), StepStatus::kInvalidInput);
}

TEST(MotionCore, ReachesAFreeTargetAndReportsTimings) {
  const LoadedScene f = loadScene("ur10e_box");
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  sceneMinimumDistance(f.model, ws, input.q, 0.0);
  ChainTarget target;
  target.valid = true;
  target.X_ST = ws.kinematics[0].X_ST;
  target.X_ST.translation() += Eigen::Vector3d(0.05, 0.0, 0.10);  // free space above the start
  input.targets[0] = target;
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(step(f.model, f.scene.config, ws, input, output), StepStatus::kOk);
    input.q = output.q_command;
    input.qd = output.qd_command;
  }
  EXPECT_LT((output.X_ST_command[0].translation() - target.X_ST.translation()).norm(), 1e-4);
  EXPECT_GT(output.total_time_us, 0.0);
  EXPECT_GE(output.total_time_us, output.ik_time_us);
  EXPECT_FALSE(output.chains[0].constraints_active);
}

TEST(MotionCore, PushesAStateInsideTheClearanceOut) {
  const LoadedScene f = loadScene("ur10e_box");
  ControllerConfig config = f.scene.config;
  config.clearance = 0.01;
  // Start touching the box face (target on the surface), then the target stays: the CDS pushes to rho_0.
  ChainTarget target;
  target.valid = true;
  target.X_ST.translation() = Eigen::Vector3d(0.0, -0.68, 0.0);
  target.X_ST.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  std::array<ChainTarget, kMaxChains> targets{};
  targets[0] = target;
  std::string why;
  const auto start = findCollisionFreeIk(f.model, config, targets, {}, why);
  ASSERT_TRUE(start) << why;
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = start->q;
  input.qd = SceneVector::Zero(f.model.total_dof);
  input.targets = targets;
  for (int k = 0; k < 400; ++k) {
    step(f.model, config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
  }
  EXPECT_NEAR(output.chains[0].min_distance, config.clearance, 2e-4);
  EXPECT_TRUE(output.chains[0].constraints_active);
  EXPECT_TRUE(output.pgs.converged);
  EXPECT_LE(output.pgs.residual, config.pgs_tolerance)
      << output.pgs.iterations << " iterations, " << output.contact_count << " contacts";
}

TEST(MotionCore, RuntimeAttachedShapesAreAvoidedAndCanBeRemoved) {
  const LoadedScene f = loadScene("ur10e_box");
  ControllerConfig config = f.scene.config;
  config.clearance = 0.01;
  // The tool presses on the box's front face; then a 10 cm long grasped block is attached ahead of the flange.
  ChainTarget target;
  target.valid = true;
  target.X_ST.translation() = Eigen::Vector3d(0.0, -0.68, 0.0);  // on the front face
  target.X_ST.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  std::array<ChainTarget, kMaxChains> targets{};
  targets[0] = target;
  std::string why;
  const auto start = findCollisionFreeIk(f.model, config, targets, {}, why);
  ASSERT_TRUE(start) << why;
  targets[0].X_ST.translation().y() = -0.70;  // then 2 cm inside it: the tool presses on the face
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = start->q;
  input.qd = SceneVector::Zero(f.model.total_dof);
  input.targets = targets;
  auto run = [&](int cycles) {
    for (int k = 0; k < cycles; ++k) {
      step(f.model, config, ws, input, output);
      input.q = output.q_command;
      input.qd = output.qd_command;
    }
  };
  run(300);
  const double flange_y = output.X_ST_command[0].translation().y();
  EXPECT_NEAR(flange_y, -0.68 + 0.01, 5e-4);
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  X_LG.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);  // along tool0's z (into the box), wrist_3 frame = tool0 here
  const int tool_link = f.model.chains[0].dof();
  ASSERT_TRUE(attachShape(f.model, ws, "arm", 0, tool_link, f.model.chains[0].X_LT * X_LG,
                          std::make_shared<fcl::Boxd>(0.04, 0.04, 0.10)));
  EXPECT_FALSE(attachShape(f.model, ws, "arm", 7, tool_link, X_LG, nullptr));
  EXPECT_FALSE(attachShape(f.model, ws, "leg", 0, tool_link, X_LG, nullptr));
  run(400);
  // The block's far end is now what keeps the clearance: the flange backs off by its length.
  EXPECT_NEAR(output.X_ST_command[0].translation().y(), -0.68 + 0.01 + 0.10, 1e-3);
  EXPECT_GE(output.chains[0].min_distance, config.clearance - 5e-4);
  ASSERT_TRUE(attachShape(f.model, ws, "arm", 0, tool_link, Eigen::Isometry3d::Identity(), nullptr));
  run(400);
  EXPECT_NEAR(output.X_ST_command[0].translation().y(), flange_y, 5e-4);
}

TEST(MotionCore, BimanualChainsAvoidEachOther) {
  const LoadedScene f = loadScene("bimanual_ur5");
  ASSERT_EQ(f.model.chains.size(), 2u);
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  sceneMinimumDistance(f.model, ws, input.q, 0.0);
  // Both tools asked to the same point between them: they must stop at the self clearance.
  const Eigen::Vector3d meeting = 0.5 * (ws.kinematics[0].X_ST.translation() + ws.kinematics[1].X_ST.translation());
  for (int c = 0; c < 2; ++c) {
    input.targets[static_cast<std::size_t>(c)].valid = true;
    input.targets[static_cast<std::size_t>(c)].X_ST = ws.kinematics[static_cast<std::size_t>(c)].X_ST;
    input.targets[static_cast<std::size_t>(c)].X_ST.translation() = meeting;
  }
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    step(f.model, f.scene.config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    for (int c = 0; c < 2; ++c) {
      worst =
          std::max(worst, f.scene.config.self_clearance - output.chains[static_cast<std::size_t>(c)].min_self_distance);
    }
  }
  EXPECT_TRUE(output.chains[0].constraints_active || output.chains[1].constraints_active);
  EXPECT_LT(worst, 1e-3);
}

/// The scan skips a pair whose last exact distance, less how far its bodies moved since, is beyond its
/// cutoff. That must never hide a contact: along a moving bimanual run (with an attached shape added and then
/// swapped),
/// the workspace that remembers distances finds the same contacts and distances as a fresh one.
TEST(MotionCore, RememberedDistancesNeverHideAContact) {
  const LoadedScene f = loadScene("bimanual_ur5");
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  sceneMinimumDistance(f.model, ws, input.q, 0.0);
  std::array<Eigen::Isometry3d, 2> start{ws.kinematics[0].X_ST, ws.kinematics[1].X_ST};
  const Eigen::Vector3d centre(0.55, 0.0, -0.10);
  constexpr double kRange = 0.03;
  const int tool_link = f.model.chains[0].dof();
  auto attachBar = [&](Workspace& workspace, int k) {
    const double length = k >= 1250 ? 0.60 : 0.04;
    return attachShape(f.model, workspace, "left", 0, tool_link, Eigen::Isometry3d::Identity(),
                       std::make_shared<fcl::Boxd>(0.04, 0.04, length));
  };
  long compared_contacts = 0;
  for (int k = 0; k < 1500; ++k) {
    const double phase = 0.5 - 0.5 * std::cos(2.0 * M_PI * k / 500.0);
    for (std::size_t c = 0; c < 2; ++c) {
      input.targets[c].valid = true;
      input.targets[c].X_ST = start[c];
      input.targets[c].X_ST.translation() += phase * (centre - start[c].translation());
    }
    // A grasped cube from cycle 700, swapped for a long bar in the same slot at cycle 1250.
    if (k == 700 || k == 1250) {
      ASSERT_TRUE(attachBar(ws, k));
    }
    step(f.model, f.scene.config, ws, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    if (k % 10 != 0 && (k < 1250 || k > 1270)) continue;  // and every cycle right after the swap
    Workspace fresh(f.model);
    if (k >= 700) {
      ASSERT_TRUE(attachBar(fresh, k));
    }
    const double remembered = sceneMinimumDistance(f.model, ws, input.q, kRange);
    const double exact = sceneMinimumDistance(f.model, fresh, input.q, kRange);
    if (exact <= kRange) {
      EXPECT_NEAR(remembered, exact, 1e-9) << "cycle " << k;
    }
    ASSERT_EQ(ws.contact_count, fresh.contact_count) << "cycle " << k;
    for (int i = 0; i < fresh.contact_count; ++i) {
      EXPECT_EQ(ws.contacts[static_cast<std::size_t>(i)].pair, fresh.contacts[static_cast<std::size_t>(i)].pair);
      EXPECT_EQ(ws.contacts[static_cast<std::size_t>(i)].feature, fresh.contacts[static_cast<std::size_t>(i)].feature);
      EXPECT_NEAR(ws.contacts[static_cast<std::size_t>(i)].distance,
                  fresh.contacts[static_cast<std::size_t>(i)].distance, 1e-9);
      ++compared_contacts;
    }
  }
  EXPECT_GT(compared_contacts, 100);
}

TEST(MotionCore, RememberedDistancesDoNotChangeTheCommands) {
  // The same run twice, one workspace remembering distances, the other with its memory voided before every
  // cycle: the skip is exact, so the contacts, the iterations and the commands are the same at every cycle.
  const LoadedScene f = loadScene("bimanual_ur5");
  Workspace remembering(f.model);
  Workspace forgetting(f.model);
  StepInput input;
  StepOutput with_memory;
  StepOutput without_memory;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  sceneMinimumDistance(f.model, remembering, input.q, 0.0);
  const std::array<Eigen::Isometry3d, 2> start{remembering.kinematics[0].X_ST, remembering.kinematics[1].X_ST};
  const Eigen::Vector3d centre(0.55, 0.0, -0.10);
  int active_cycles = 0;
  long queries_with_memory = 0;
  long queries_without_memory = 0;
  for (int k = 0; k < 1000; ++k) {
    const double phase = 0.5 - 0.5 * std::cos(2.0 * M_PI * k / 500.0);
    for (std::size_t c = 0; c < 2; ++c) {
      input.targets[c].valid = true;
      input.targets[c].X_ST = start[c];
      input.targets[c].X_ST.translation() += phase * (centre - start[c].translation());
    }
    std::fill(forgetting.pair_distance_reference.begin(), forgetting.pair_distance_reference.end(),
              -std::numeric_limits<double>::infinity());
    step(f.model, f.scene.config, remembering, input, with_memory);
    step(f.model, f.scene.config, forgetting, input, without_memory);
    ASSERT_EQ(remembering.contact_count, forgetting.contact_count) << "cycle " << k;
    ASSERT_EQ(with_memory.pgs.iterations, without_memory.pgs.iterations) << "cycle " << k;
    ASSERT_LE((with_memory.q_command - without_memory.q_command).cwiseAbs().maxCoeff(), 1e-12) << "cycle " << k;
    ASSERT_LE((with_memory.qd_command - without_memory.qd_command).cwiseAbs().maxCoeff(), 1e-12) << "cycle " << k;
    if (remembering.contact_count > 0) ++active_cycles;
    queries_with_memory += with_memory.distance_queries;
    queries_without_memory += without_memory.distance_queries;
    input.q = with_memory.q_command;
    input.qd = with_memory.qd_command;
  }
  EXPECT_GT(active_cycles, 100) << "the run never brought the arms into contact range";
  EXPECT_LT(queries_with_memory, queries_without_memory) << "the memory skipped nothing";
}

}  // namespace
}  // namespace cdik::core
