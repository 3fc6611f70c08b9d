// The start-up IK's branch choice (ik_search.hpp) on ur10e_box with a wall behind the robot: the branch nearest
// to the default posture (elbow up) swings its elbow into the wall when the operator draws the tool 25 cm
// towards the base, the elbow-down branch does not. Given only the first pose the search keeps the nearest
// branch; given the first poses it chooses the elbow-down one, and step() shows why: from the nearest branch
// the arm stalls against the wall (blocked), from the chosen one it follows at the clearance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdik/core/ik_search.hpp"
#include "cdik/core/kinematics.hpp"
#include "cdik/core/motion_core.hpp"
#include "cdik/core/tracking_monitor.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

constexpr double kDt = 0.008;
constexpr double kTravelY = 0.25;    // m, towards the base
constexpr double kTravelTime = 2.0;  // s, minimum-jerk

struct WallScene {
  testing::LoadedScene f;
  Eigen::Isometry3d X_ST0;  // the tool at the default posture
};

/// ur10e_box and a 50 x 10 x 40 cm wall centred 25 cm behind the base at the elbow's height (its face 20 cm
/// behind the elbow of the default posture).
WallScene wallScene() {
  WallScene scene{testing::loadScene("ur10e_box"), {}};
  ObstacleSpec wall;
  wall.name = "wall";
  wall.shape.type = ShapeSpec::Type::kBox;
  wall.shape.box_size = Eigen::Vector3d(0.5, 0.1, 0.4);
  wall.X_SG.translation() = Eigen::Vector3d(0.0, 0.25, 0.8);
  scene.f.scene.spec.obstacles.push_back(wall);
  scene.f.model = buildScene(scene.f.scene.spec);
  ChainKinematics kinematics;
  forwardKinematics(scene.f.model.chains[0], scene.f.model.chains[0].default_posture.data(), kinematics);
  scene.X_ST0 = kinematics.X_ST;
  return scene;
}

ChainTarget targetAt(const WallScene& scene, double t) {
  const double s = std::clamp(t / kTravelTime, 0.0, 1.0);
  const double f = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  ChainTarget target;
  target.valid = true;
  target.X_ST = scene.X_ST0;
  target.X_ST.translation().y() += kTravelY * f;
  return target;
}

FirstPoses firstPoses(const WallScene& scene, double seconds) {
  FirstPoses poses;
  for (double t = 0.0; t <= seconds + 1e-9; t += kDt) {
    std::array<ChainTarget, kMaxChains> targets{};
    targets[0] = targetAt(scene, t);
    poses.push_back(targets);
  }
  return poses;
}

struct Followed {
  double max_tool_error = 0.0;
  double min_distance = 1.0;
  bool blocked = false;
  std::string blocking_pair;
};

/// step() from q through the path and 1 s beyond it.
Followed follow(const WallScene& scene, const SceneVector& q) {
  const SceneModel& model = scene.f.model;
  Workspace workspace(model);
  StepInput input;
  StepOutput output;
  input.q = q;
  input.qd = SceneVector::Zero(model.total_dof);
  Followed followed;
  for (int k = 0; k * kDt < kTravelTime + 1.0; ++k) {
    input.targets[0] = targetAt(scene, k * kDt);
    step(model, scene.f.scene.config, workspace, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    followed.max_tool_error = std::max(followed.max_tool_error, output.chains[0].tool_error);
    followed.min_distance = std::min(followed.min_distance, output.chains[0].min_distance);
    if (output.chains[0].condition == TrackingCondition::kBlocked) {
      followed.blocked = true;
      const int pair = output.chains[0].blocking_pair;
      if (pair >= 0 && model.pairs[static_cast<std::size_t>(pair)].kind == PairKind::kObstacle)
        followed.blocking_pair =
            model.obstacles[static_cast<std::size_t>(model.pairs[static_cast<std::size_t>(pair)].body_b)].name;
    }
  }
  return followed;
}

TEST(IkSearch, GivenOnlyTheFirstPoseTheBranchNearestTheDefaultPostureIsKept) {
  const WallScene scene = wallScene();
  std::string why;
  const auto ik = findCollisionFreeIk(scene.f.model, scene.f.scene.config, firstPoses(scene, 0.0), {}, why);
  ASSERT_TRUE(ik) << why;
  EXPECT_EQ(ik->branch_rank, 0);
  EXPECT_GT(ik->branches, 4);  // shoulder, elbow and wrist flips
  EXPECT_LT(ik->posture_distance, 1e-3);
  EXPECT_TRUE(ik->keeps_clearance_along_path);
  EXPECT_EQ(ik->path_poses, 1);
  EXPECT_LT((ik->q_latest - ik->q).norm(), 1e-12);
  // ... and the single-target overload is the same search.
  std::array<ChainTarget, kMaxChains> targets{};
  targets[0] = targetAt(scene, 0.0);
  const auto same = findCollisionFreeIk(scene.f.model, scene.f.scene.config, targets, {}, why);
  ASSERT_TRUE(same) << why;
  EXPECT_LT((same->q - ik->q).norm(), 1e-12);
}

TEST(IkSearch, FirstPosesThatDriveTheElbowIntoAWallChooseABranchThatKeepsTheClearance) {
  const WallScene scene = wallScene();
  const ControllerConfig& config = scene.f.scene.config;
  std::string why;
  const auto nearest = findCollisionFreeIk(scene.f.model, config, firstPoses(scene, 0.0), {}, why);
  const auto chosen = findCollisionFreeIk(scene.f.model, config, firstPoses(scene, kTravelTime), {}, why);
  ASSERT_TRUE(nearest && chosen) << why;
  EXPECT_GE(chosen->branch_rank, 1);
  EXPECT_TRUE(chosen->keeps_clearance_along_path);
  EXPECT_GE(chosen->path_margin, 0.0);
  EXPECT_GT(chosen->path_poses, 40);                                           // 25 cm in 5 mm steps
  EXPECT_GT(chosen->q[1], -0.8) << "elbow down: the upper arm leans forward";  // the nearest has -pi/2
  // q_latest is the same branch at the last pose.
  ChainKinematics kinematics;
  forwardKinematics(scene.f.model.chains[0], chosen->q_latest.data(), kinematics);
  EXPECT_LT((kinematics.X_ST.translation() - targetAt(scene, kTravelTime).X_ST.translation()).norm(), 1e-4);
  EXPECT_LT((chosen->q_latest - chosen->q).cwiseAbs().maxCoeff(), 2.0);

  const Followed from_nearest = follow(scene, nearest->q);
  EXPECT_TRUE(from_nearest.blocked);
  EXPECT_EQ(from_nearest.blocking_pair, "wall");
  EXPECT_GT(from_nearest.max_tool_error, 0.05);
  const Followed from_chosen = follow(scene, chosen->q);
  EXPECT_FALSE(from_chosen.blocked);
  EXPECT_LT(from_chosen.max_tool_error, 0.005);
  EXPECT_GE(from_chosen.min_distance, config.clearance - 3e-4);
}

TEST(IkSearch, WhenNoBranchKeepsTheClearanceTheOneThatComesLeastCloseIsChosen) {
  WallScene scene = wallScene();
  // The tool itself drawn 95 cm back, into the wall: every branch's wrist goes in with it.
  FirstPoses poses = firstPoses(scene, 0.0);
  for (int i = 1; i <= 95; ++i) {
    std::array<ChainTarget, kMaxChains> targets = poses.front();
    targets[0].X_ST.translation().y() += 0.01 * i;
    poses.push_back(targets);
  }
  std::string why;
  const auto ik = findCollisionFreeIk(scene.f.model, scene.f.scene.config, poses, {}, why);
  ASSERT_TRUE(ik) << why;
  EXPECT_FALSE(ik->keeps_clearance_along_path);
  EXPECT_LT(ik->path_margin, 0.0);
  EXPECT_TRUE(std::isfinite(ik->path_margin)) << "a branch that follows the poses beats one that loses them";
}

}  // namespace
}  // namespace cdik::core
