#pragma once
// Joint names on the wire. ROS convention: a single robot uses its URDF joint names ("shoulder_pan_joint", as
// ur_robot_driver and ros2_control expect); several robots of one description get a tf_prefix-style prefix,
// "<chain>_<joint>" ("left_shoulder_pan_joint"), as ur_description's tf_prefix argument produces.
// /cdik/joint_command lists every joint of the scene in chain order; /joint_states is matched by the same names.

#include <string>
#include <vector>

#include "cdik/core/scene_model.hpp"
#include "cdik/node/node_config.hpp"

namespace cdik::node {

/// One name per scene joint (SceneVector order). Throws std::invalid_argument when names would repeat.
std::vector<std::string> sceneJointNames(const core::SceneModel& model, JointNamePrefix prefix);

}  // namespace cdik::node
