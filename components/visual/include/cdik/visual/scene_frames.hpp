#pragma once
// The frames of a scene as ROS's tf sees them: every URDF link the motion core moves (the chain's path and the
// links fixed to it), named "<chain>/<link>", each in its URDF parent, under the scene frame S. Built from the
// URDFs themselves (urdfdom), not from the core's collapsed chain, so that the transforms published on /tf are
// an account of the kinematics independent of the core's: composing them from S must give the core's
// forward kinematics (tests: to 1e-9 m / rad).
//
// Static transforms (/tf_static): S -> each chain's base link (X_SB), every fixed joint, each chain's tool frame
// when the scene offsets it from its link, and each named scene frame (SceneFile::fixed_frames). Dynamic ones
// (/tf): each actuated joint at the commanded q. Start-up only builds; dynamicTransforms() does not allocate.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "cdik/core/limits.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::visual {

/// X_PC: the pose of frame `child` in frame `parent`.
struct FrameTransform {
  std::string parent;
  std::string child;
  Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
};

/// The tf frame name of a chain's URDF link: "<chain>/<link>" (two arms may share link names).
std::string chainFrameName(const std::string& chain, const std::string& link);

class SceneFrames {
 public:
  /// Throws std::runtime_error when a chain's URDF does not parse or lacks a link the model names.
  SceneFrames(const core::SceneFile& scene, const core::SceneModel& model);

  const std::string& sceneFrame() const { return scene_frame_; }
  const std::vector<FrameTransform>& staticTransforms() const { return static_; }

  /// One per actuated joint of the model, in scene joint order (parent and child set; X_PC at q = 0).
  std::size_t dynamicCount() const { return moving_.size(); }
  /// Sets X_PC of out[i] (out as initialised by initialDynamicTransforms()) for q (scene order, rad or m).
  void dynamicTransforms(const core::SceneVector& q, std::vector<FrameTransform>& out) const;
  std::vector<FrameTransform> initialDynamicTransforms() const;

  /// The frame of the core's link `link` of chain `chain` (ChainModel::link_names), and of its tool.
  std::string linkFrame(int chain, int link) const;
  std::string toolFrame(int chain) const;

 private:
  struct MovingJoint {
    std::string parent;
    std::string child;
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< the joint's origin in the parent link
    Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       ///< unit axis in the joint frame
    bool prismatic = false;
    int dof_index = 0;  ///< index in a SceneVector
  };

  std::string scene_frame_;
  std::vector<std::string> chain_names_;
  std::vector<std::vector<std::string>> link_names_;  ///< per chain, ChainModel::link_names
  std::vector<std::string> tool_frames_;
  std::vector<FrameTransform> static_;
  std::vector<MovingJoint> moving_;
};

}  // namespace cdik::visual
