#pragma once
// The text of /robot_description: one URDF of the whole scene, as a ROS tool (RViz's RobotModel, Foxglove's
// URDF layer) loads it against /tf. Each chain's URDF, its links and joints renamed "<chain>/<name>" (the frames
// of scene_frames.hpp), hung from a root link named after the scene frame by a fixed joint at X_SB; only the
// links the motion core moves are kept. Mesh filenames are resolved to file:// URIs of existing files
// (package:// through the package search path, relative paths against the URDF's folder), so a consumer on this
// host needs no ROS package path. Elements that name joints of the original robot (transmission, gazebo, ros2_control)
// are dropped: they would name joints that no longer exist under those names.

#include <string>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::visual {

/// Throws std::runtime_error naming the chain and the element when a URDF cannot be read or a mesh not found.
std::string sceneRobotDescription(const core::SceneFile& scene, const core::SceneModel& model);

}  // namespace cdik::visual
