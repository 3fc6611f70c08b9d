// The real map (geb079, a scanned corridor at 8 cm) around the UR10e: distances equal FCL's exact octree
// distance, and the loop keeps its clearance from the voxels while it sweeps through them.
#include <gtest/gtest.h>

#include <random>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/map_builder.hpp"
#include "cdik/obstacles/static_octomaps.hpp"
#include "support/query_fixtures.hpp"

namespace cdik::obstacles {
namespace {

class Geb079Scene : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto path = testing::geb079Path();
    if (!path) GTEST_SKIP() << "../shared/data/octomap/geb079.bt not found (set CDIK_SHARED_DIR)";
    scene_ = core::loadSceneFile("ur10e_box");
    model_ = core::buildScene(scene_.spec);
    MapContext context;
    context.frames = sceneFrameTable(scene_, model_);
    context.crop_S = robotReachSpheres(model_, 0.1);
    OctomapMessage message = readOctomapFile(path->string());
    message.frame_id = "world";
    message.origin_position_F = testing::geb079Placement().translation();
    const MapBuildResult built = buildObstacleMap(message, {}, context);
    ASSERT_TRUE(built.field) << built.error;
    stats_ = built.stats;
    MapLayer layer;
    layer.field = built.field;
    snapshot_ = std::make_unique<ObstacleSnapshot>(std::vector<MapLayer>{layer}, HitSelection{});
    tree_ = std::make_shared<octomap::OcTree>(path->string());
  }

  core::SceneFile scene_;
  core::SceneModel model_;
  MapBuildStats stats_;
  std::unique_ptr<ObstacleSnapshot> snapshot_;
  std::shared_ptr<octomap::OcTree> tree_;
};

TEST_F(Geb079Scene, CropAndMerge) {
  EXPECT_EQ(stats_.tree_leaves, 428144u);
  EXPECT_GT(stats_.occupied_leaves, 500u);
  EXPECT_LT(stats_.boxes, stats_.occupied_leaves) << "merging should reduce the count";
  RecordProperty("occupied_leaves_in_reach", static_cast<int>(stats_.occupied_leaves));
  RecordProperty("boxes", static_cast<int>(stats_.boxes));
}

TEST_F(Geb079Scene, LinkDistancesEqualFclOctreeDistance) {
  core::Workspace workspace(model_);
  std::mt19937 random(4);
  int compared = 0;
  for (int trial = 0; trial < 25; ++trial) {
    core::SceneVector q(model_.total_dof);
    for (int j = 0; j < model_.total_dof; ++j) {
      const core::JointModel& joint = model_.chains[0].joints[static_cast<std::size_t>(j)];
      std::uniform_real_distribution<double> angle(std::max(joint.position_min, -M_PI),
                                                   std::min(joint.position_max, M_PI));
      q[j] = angle(random);
    }
    core::sceneMinimumDistance(model_, workspace, q, 0.0);  // places the bodies
    for (std::size_t b = 0; b < model_.robot_bodies.size(); ++b) {
      const core::CollisionBody& body = model_.robot_bodies[b];
      if (!body.geometry) continue;  // an empty attachment slot
      const double exact = testing::fclOctreeDistance(tree_, testing::geb079Placement(), *body.geometry,
                                                      workspace.X_S_robot_geometry[b]);
      if (!(exact > 0.0)) continue;
      std::array<core::ObstacleHit, 4> hits;
      double nearest = 0.0;
      const double range = 0.3;
      snapshot_->closestObstacles(*body.geometry, workspace.X_S_robot_geometry[b], workspace.p_S_robot_center[b],
                                  body.bounding_radius, range, hits.data(), 4, nearest);
      if (exact <= range) {
        ++compared;
        EXPECT_NEAR(nearest, exact, 1e-5) << body.name << " trial " << trial;
      } else {
        EXPECT_LE(nearest, exact + 1e-9) << body.name;
        EXPECT_GT(nearest, range);
      }
    }
  }
  EXPECT_GT(compared, 10);
}

TEST_F(Geb079Scene, LoopKeepsItsClearanceFromTheVoxels) {
  core::Workspace workspace(model_);
  core::StepInput input;
  core::StepOutput output;
  input.q = model_.chains[0].default_posture;
  input.qd = core::SceneVector::Zero(model_.total_dof);
  input.dynamic_obstacles = snapshot_.get();
  ASSERT_GT(core::sceneMinimumDistance(model_, workspace, input.q, 1.0, snapshot_.get()), scene_.config.clearance);
  const core::ControllerConfig& config = scene_.config;
  // The tool sweeps a full circle about the base, 0.3 m up and 1.05 m out, pointing down, in 20 s.
  int cycles_with_map_contacts = 0;
  double min_map_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2500; ++k) {
    const double angle = 2.0 * M_PI * k / 2500.0;
    input.targets[0].valid = true;
    input.targets[0].X_ST = Eigen::Isometry3d::Identity();
    input.targets[0].X_ST.translation() = Eigen::Vector3d(1.05 * std::cos(angle), 1.05 * std::sin(angle), 0.3);
    input.targets[0].X_ST.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const core::StepStatus status = core::step(model_, config, workspace, input, output);
    ASSERT_NE(status, core::StepStatus::kPenetration) << "cycle " << k;
    ASSERT_NE(status, core::StepStatus::kInvalidInput);
    input.q = output.q_command;
    input.qd = output.qd_command;
    bool map_contact = false;
    for (int c = 0; c < workspace.contact_count; ++c) {
      const core::Contact& contact = workspace.contacts[static_cast<std::size_t>(c)];
      if (contact.pair >= 0) continue;
      map_contact = true;
      min_map_distance = std::min(min_map_distance, contact.distance);
    }
    cycles_with_map_contacts += map_contact ? 1 : 0;
  }
  RecordProperty("cycles_with_map_contacts", cycles_with_map_contacts);
  EXPECT_GT(cycles_with_map_contacts, 50) << "the sweep should pass near the voxels";
  EXPECT_GE(min_map_distance, config.clearance - 1e-3);
}

}  // namespace
}  // namespace cdik::obstacles
