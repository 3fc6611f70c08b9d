// The tf frames against the core's forward kinematics: composed from the scene frame, each link frame and each
// tool frame equals forwardKinematics() to 1e-9 at random joint positions, on the single-arm and the bimanual
// embedded scenes (the frames come from the URDFs through urdfdom, the core's from its collapsed chain).
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "cdik/core/kinematics.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/visual/scene_frames.hpp"

namespace cdik::visual {
namespace {

struct Tree {
  std::map<std::string, FrameTransform> by_child;

  explicit Tree(const std::vector<FrameTransform>& a, const std::vector<FrameTransform>& b) {
    for (const auto* list : {&a, &b}) {
      for (const FrameTransform& transform : *list) {
        EXPECT_TRUE(by_child.emplace(transform.child, transform).second) << transform.child << " has two parents";
      }
    }
  }

  /// X_SF by walking up from `frame` to `root`.
  Eigen::Isometry3d inRoot(const std::string& frame, const std::string& root) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    std::string current = frame;
    for (int depth = 0; current != root; ++depth) {
      const auto found = by_child.find(current);
      if (found == by_child.end() || depth > 100) {
        ADD_FAILURE() << frame << " does not reach " << root << " (stuck at " << current << ")";
        return X;
      }
      X = found->second.X_PC * X;
      current = found->second.parent;
    }
    return X;
  }
};

void expectSamePose(const Eigen::Isometry3d& expected, const Eigen::Isometry3d& actual, const std::string& what) {
  EXPECT_LT((expected.translation() - actual.translation()).norm(), 1e-9) << what;
  EXPECT_LT((expected.linear() - actual.linear()).cwiseAbs().maxCoeff(), 1e-9) << what;
}

void checkScene(const std::string& name) {
  const core::SceneFile scene = core::loadSceneFile(name);
  const core::SceneModel model = core::buildScene(scene.spec);
  const SceneFrames frames(scene, model);
  ASSERT_EQ(frames.dynamicCount(), static_cast<std::size_t>(model.total_dof));
  std::vector<FrameTransform> moving = frames.initialDynamicTransforms();
  std::mt19937 random(7);
  for (int sample = 0; sample < 200; ++sample) {
    core::SceneVector q(model.total_dof);
    for (const core::ChainModel& chain : model.chains) {
      for (int j = 0; j < chain.dof(); ++j) {
        const core::JointModel& joint = chain.joints[static_cast<std::size_t>(j)];
        std::uniform_real_distribution<double> within(std::max(joint.position_min, -6.3),
                                                      std::min(joint.position_max, 6.3));
        q[chain.dof_offset + j] = within(random);
      }
    }
    frames.dynamicTransforms(q, moving);
    const Tree tree(frames.staticTransforms(), moving);
    for (std::size_t c = 0; c < model.chains.size(); ++c) {
      const core::ChainModel& chain = model.chains[c];
      core::ChainKinematics kinematics;
      core::forwardKinematics(chain, q.data() + chain.dof_offset, kinematics);
      for (int link = 0; link <= chain.dof(); ++link) {
        const std::string frame = frames.linkFrame(static_cast<int>(c), link);
        expectSamePose(kinematics.X_SL[static_cast<std::size_t>(link)], tree.inRoot(frame, frames.sceneFrame()),
                       name + " " + frame);
      }
      const std::string tool = frames.toolFrame(static_cast<int>(c));
      expectSamePose(kinematics.X_ST, tree.inRoot(tool, frames.sceneFrame()), name + " " + tool);
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(SceneFrames, ComposedFromTheSceneFrameTheyAreTheCoresForwardKinematics) {
  checkScene("ur10e_box");
}

TEST(SceneFrames, BothArmsOfTheBimanualSceneHaveTheirOwnFrames) {
  checkScene("bimanual_ur5");
  const core::SceneFile scene = core::loadSceneFile("bimanual_ur5");
  const core::SceneModel model = core::buildScene(scene.spec);
  const SceneFrames frames(scene, model);
  ASSERT_EQ(model.chains.size(), 2u);
  EXPECT_NE(frames.linkFrame(0, 1), frames.linkFrame(1, 1));
  EXPECT_EQ(frames.linkFrame(0, 1), model.chains[0].name + "/" + model.chains[0].link_names[1]);
}

TEST(SceneFrames, FixedLinksOfTheUrdfAreStaticFramesOfTheirParents) {
  const core::SceneFile scene = core::loadSceneFile("ur10e_box");
  const core::SceneModel model = core::buildScene(scene.spec);
  const SceneFrames frames(scene, model);
  // The UR URDF's fixed links (base_link_inertia, flange, tool0) are frames too, each in its URDF parent.
  std::map<std::string, std::string> parent;
  for (const FrameTransform& transform : frames.staticTransforms()) parent[transform.child] = transform.parent;
  EXPECT_EQ(parent["arm/base_link"], scene.scene_frame);
  EXPECT_EQ(parent["arm/tool0"], "arm/flange");
  EXPECT_EQ(parent["arm/flange"], "arm/wrist_3_link");
  EXPECT_EQ(frames.toolFrame(0), "arm/tool0");
}

}  // namespace
}  // namespace cdik::visual
