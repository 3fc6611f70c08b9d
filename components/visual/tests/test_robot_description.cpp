// /robot_description's URDF: it parses (urdfdom), hangs every chain from the scene frame, names its links as
// the tf frames are named, keeps the joints' kinematics, and every mesh it names is a file:// URI of a file
// that exists (what RViz and Foxglove load without a ROS package path).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <filesystem>
#include <set>

#include "cdik/core/scene_builder.hpp"
#include "cdik/visual/robot_description.hpp"
#include "cdik/visual/scene_frames.hpp"

namespace cdik::visual {
namespace {

std::set<std::string> frameNames(const SceneFrames& frames, const core::SceneModel& model) {
  std::set<std::string> names{frames.sceneFrame()};
  for (const FrameTransform& transform : frames.staticTransforms()) names.insert(transform.child);
  for (const FrameTransform& transform : frames.initialDynamicTransforms()) names.insert(transform.child);
  (void)model;
  return names;
}

void checkScene(const std::string& name) {
  const core::SceneFile scene = core::loadSceneFile(name);
  const core::SceneModel model = core::buildScene(scene.spec);
  const std::string text = sceneRobotDescription(scene, model);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  ASSERT_TRUE(urdf) << text.substr(0, 2000);
  EXPECT_EQ(urdf->getRoot()->name, scene.scene_frame);

  // Every URDF link is a tf frame and every link frame of a chain is a URDF link (named fixed frames of the
  // scene are tf frames only).
  const SceneFrames frames(scene, model);
  const std::set<std::string> tf_frames = frameNames(frames, model);
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  std::set<std::string> urdf_links;
  for (const urdf::LinkSharedPtr& link : links) {
    urdf_links.insert(link->name);
    EXPECT_EQ(tf_frames.count(link->name), 1u) << link->name << " has no tf frame";
    for (const urdf::VisualSharedPtr& visual : link->visual_array) {
      if (!visual->geometry || visual->geometry->type != urdf::Geometry::MESH) continue;
      const std::string uri = static_cast<const urdf::Mesh&>(*visual->geometry).filename;
      ASSERT_EQ(uri.rfind("file://", 0), 0u) << link->name << ": " << uri;
      EXPECT_TRUE(std::filesystem::exists(uri.substr(7))) << uri;
    }
  }
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    for (int link = 0; link <= model.chains[c].dof(); ++link) {
      EXPECT_EQ(urdf_links.count(frames.linkFrame(static_cast<int>(c), link)), 1u);
    }
  }

  // The actuated joints: one per model joint, with its axis and limits, between the frames tf uses.
  for (const core::ChainModel& chain : model.chains) {
    for (const core::JointModel& joint : chain.joints) {
      const urdf::JointConstSharedPtr urdf_joint = urdf->getJoint(chain.name + "/" + joint.name);
      ASSERT_TRUE(urdf_joint) << chain.name << "/" << joint.name;
      const Eigen::Vector3d axis(urdf_joint->axis.x, urdf_joint->axis.y, urdf_joint->axis.z);
      EXPECT_LT((axis.normalized() - joint.axis_J).norm(), 1e-12);
      ASSERT_TRUE(urdf_joint->limits);
      EXPECT_DOUBLE_EQ(urdf_joint->limits->lower, joint.position_min);
      EXPECT_DOUBLE_EQ(urdf_joint->limits->upper, joint.position_max);
    }
    // The mount joint places the base at X_SB.
    const urdf::JointConstSharedPtr mount = urdf->getJoint(chain.name + "/mount");
    ASSERT_TRUE(mount);
    const urdf::Pose& pose = mount->parent_to_joint_origin_transform;
    EXPECT_NEAR(pose.position.x, chain.X_SB.translation().x(), 1e-12);
    EXPECT_NEAR(pose.position.y, chain.X_SB.translation().y(), 1e-12);
    EXPECT_NEAR(pose.position.z, chain.X_SB.translation().z(), 1e-12);
    const Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    EXPECT_LT((rotation.toRotationMatrix() - chain.X_SB.linear()).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(RobotDescription, TheSingleArmSceneIsOneUrdfOnTheTfFramesWithFileMeshes) {
  checkScene("ur10e_box");
}

TEST(RobotDescription, BothArmsOfTheBimanualSceneAreInOneUrdfWithoutClashes) {
  checkScene("bimanual_ur5");
}

}  // namespace
}  // namespace cdik::visual
