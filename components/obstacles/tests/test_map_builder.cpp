// One message into a map: frames, origin, crop to the robots' reach, and every rejection with its reason.
#include <gtest/gtest.h>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/obstacles/map_builder.hpp"
#include "support/octomap_fixtures.hpp"

namespace cdik::obstacles {
namespace {

using testing::binaryMessage;
using testing::fullMessage;

MapContext worldOnly() {
  MapContext context;
  context.frames["world"] = Eigen::Isometry3d::Identity();
  return context;
}

octomap::OcTree smallBlock() {
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.0, 0.0, 0.0}, {0.2, 0.1, 0.1});
  return tree;
}

std::string rejectionOf(const OctomapMessage& message, const MapBuildOptions& options = {},
                        const MapContext& context = worldOnly()) {
  const MapBuildResult result = buildObstacleMap(message, options, context);
  EXPECT_EQ(result.field == nullptr, !result.error.empty());
  return result.error;
}

TEST(SceneFrames, Ur10eBoxAndBimanual) {
  const core::SceneFile ur10e = core::loadSceneFile("ur10e_box");
  const FrameTable frames = sceneFrameTable(ur10e, core::buildScene(ur10e.spec));
  EXPECT_EQ(frames.count("world"), 1u);
  EXPECT_EQ(frames.count("arm/base"), 1u);
  EXPECT_EQ(frames.count("base_link"), 1u);
  core::SceneFile bimanual = core::loadSceneFile("bimanual_ur5");
  Eigen::Isometry3d X_SC = Eigen::Isometry3d::Identity();
  X_SC.translation() = Eigen::Vector3d(1.0, 0.0, 1.5);
  bimanual.fixed_frames["camera"] = X_SC;
  const core::SceneModel model = core::buildScene(bimanual.spec);
  const FrameTable both = sceneFrameTable(bimanual, model);
  EXPECT_EQ(both.count("base_link"), 0u) << "two chains share the name: ambiguous";
  ASSERT_EQ(both.count("right/base"), 1u);
  EXPECT_TRUE(both.at("right/base").isApprox(model.findChain("right")->X_SB));
  EXPECT_TRUE(both.at("camera").isApprox(X_SC));
}

TEST(SceneFrames, ReachSpheresContainTheRobotAtEveryPose) {
  const core::SceneFile scene = core::loadSceneFile("ur10e_box");
  const core::SceneModel model = core::buildScene(scene.spec);
  const auto spheres = robotReachSpheres(model, 0.0);
  ASSERT_EQ(spheres.size(), 1u);
  EXPECT_GT(spheres[0].radius, 1.2);  // the UR10e reaches 1.3 m
  EXPECT_LT(spheres[0].radius, 2.2);
}

TEST(MapBuilder, BinaryAndFullGiveTheSameBoxes) {
  const octomap::OcTree tree = smallBlock();
  const MapBuildResult binary = buildObstacleMap(binaryMessage(tree), {}, worldOnly());
  const MapBuildResult full = buildObstacleMap(fullMessage(tree), {}, worldOnly());
  ASSERT_TRUE(binary.field && full.field) << binary.error << full.error;
  ASSERT_EQ(binary.field->boxes().size(), 1u);
  const MapBox& box = binary.field->boxes()[0];
  EXPECT_TRUE(box.center_M.isApprox(Eigen::Vector3d(0.1, 0.05, 0.05)));
  EXPECT_TRUE(box.half_M.isApprox(Eigen::Vector3d(0.1, 0.05, 0.05)));
  EXPECT_EQ(full.field->boxes().size(), 1u);
}

TEST(MapBuilder, OriginAndFrameAreHonoured) {
  MapContext context = worldOnly();
  Eigen::Isometry3d X_SF = Eigen::Isometry3d::Identity();
  X_SF.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  context.frames["camera"] = X_SF;
  OctomapMessage message = binaryMessage(smallBlock(), "camera");
  // OctomapWithPose: the octree's origin a quarter turn about z and 0.5 m along x in the camera frame.
  message.origin_position_F = Eigen::Vector3d(0.5, 0.0, 0.0);
  message.origin_orientation_F = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const MapBuildResult result = buildObstacleMap(message, {}, context);
  ASSERT_TRUE(result.field) << result.error;
  const Eigen::Vector3d center_S = result.X_SM * result.field->boxes()[0].center_M;
  EXPECT_TRUE(center_S.isApprox(Eigen::Vector3d(0.5 - 0.05, 0.1, 1.05))) << center_S.transpose();
}

TEST(MapBuilder, CropKeepsOnlyTheReach) {
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.5, 0.0, 0.0}, {0.6, 0.1, 0.1});  // inside the sphere
  testing::fillBox(tree, {3.0, 0.0, 0.0}, {3.1, 0.1, 0.1});  // far outside
  MapContext context = worldOnly();
  context.crop_S.push_back({Eigen::Vector3d::Zero(), 1.0});
  const MapBuildResult result = buildObstacleMap(binaryMessage(tree), {}, context);
  ASSERT_TRUE(result.field) << result.error;
  ASSERT_EQ(result.field->boxes().size(), 1u);
  EXPECT_LT(result.field->boxes()[0].center_M.x(), 1.0);
}

TEST(MapBuilder, OccupancyThresholdIsConfigurable) {
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.0, 0.0, 0.0}, {0.1, 0.1, 0.1}, octomap::logodds(0.6));
  MapBuildOptions options;
  EXPECT_EQ(buildObstacleMap(fullMessage(tree), options, worldOnly()).stats.boxes, 1u);
  options.occupancy_threshold = 0.7;
  EXPECT_EQ(buildObstacleMap(fullMessage(tree), options, worldOnly()).stats.boxes, 0u);
  options.occupancy_threshold = 1.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
}

TEST(MapBuilder, EveryRejectionHasAReason) {
  const OctomapMessage good = binaryMessage(smallBlock());
  ASSERT_EQ(rejectionOf(good), "");
  OctomapMessage message = good;
  message.id = "OcTreeStamped";
  EXPECT_NE(rejectionOf(message).find("tree type 'OcTreeStamped'"), std::string::npos);
  message = good;
  message.id = "ColorOcTree";
  EXPECT_NE(rejectionOf(message).find("only 'OcTree' is read in binary"), std::string::npos);
  for (const double resolution : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    message = good;
    message.resolution = resolution;
    EXPECT_NE(rejectionOf(message).find("resolution"), std::string::npos);
  }
  message = good;
  message.data.resize(message.data.size() - 1);
  EXPECT_NE(rejectionOf(message).find("ends before the tree is complete"), std::string::npos);
  message = good;
  message.data.push_back(7);
  EXPECT_NE(rejectionOf(message).find("left over"), std::string::npos);
  message = good;
  message.data.assign(34, 0);
  for (std::size_t i = 0; i < 34; i += 2) message.data[i] = 0x03;  // child 0 inner at 17 levels
  EXPECT_NE(rejectionOf(message).find("deeper than octomap's 16 levels"), std::string::npos);
  MapBuildOptions small;
  small.max_payload_bytes = good.data.size() - 1;
  EXPECT_NE(rejectionOf(good, small).find("over the limit"), std::string::npos);
  message = good;
  message.frame_id = "odom";
  EXPECT_NE(rejectionOf(message).find("frame 'odom' is not a frame of the scene (known: world)"), std::string::npos);
  message = good;
  message.origin_orientation_F = Eigen::Quaterniond(0.5, 0.0, 0.0, 0.0);
  EXPECT_NE(rejectionOf(message).find("unit quaternion"), std::string::npos);
  message = good;
  message.origin_position_F.x() = std::nan("");
  EXPECT_NE(rejectionOf(message).find("not finite"), std::string::npos);
  message = good;
  MapBuildOptions few;
  few.max_boxes = 1;
  octomap::OcTree two(0.05);
  two.updateNode(octomap::point3d(0.0f, 0.0f, 0.0f), true);
  two.updateNode(octomap::point3d(1.0f, 1.0f, 1.0f), true);
  EXPECT_NE(rejectionOf(binaryMessage(two), few).find("over the limit of 1"), std::string::npos);
}

}  // namespace
}  // namespace cdik::obstacles
