#pragma once
// Helpers shared by the core's tests: scenes built from the embedded descriptions.

#include <regex>
#include <string>

#include "cdik/core/embedded_description.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"

namespace cdik::core::testing {

/// The embedded robot's URDF without its collision elements: kinematics and inertia only.
inline std::string urdfWithoutCollision(const std::string& robot) {
  const std::string urdf = embeddedRobotUrdf(robot, "package://cdik_description/meshes/" + robot + "/collision/");
  return std::regex_replace(urdf, std::regex("<collision>[\\s\\S]*?</collision>"), "");
}

/// A one-chain scene of an embedded robot, no geometry, base at the scene origin, tool tool0.
inline SceneModel kinematicScene(const std::string& robot) {
  SceneSpec spec;
  ChainSpec chain;
  chain.name = "arm";
  chain.urdf_xml = urdfWithoutCollision(robot);
  chain.base_link = "base_link";
  chain.tool_link = "tool0";
  spec.chains.push_back(chain);
  return buildScene(spec);
}

}  // namespace cdik::core::testing
