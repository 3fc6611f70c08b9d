#pragma once
// Helpers shared by the core's tests: scenes built from the embedded descriptions and embedded scene files.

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

/// An embedded scene file (its parameters and spec) and the model built from it.
struct LoadedScene {
  SceneFile scene;
  SceneModel model;
};

inline LoadedScene loadScene(const std::string& name) {
  LoadedScene loaded{loadSceneFile(name), {}};
  loaded.model = buildScene(loaded.scene.spec);
  return loaded;
}

/// Every chain at its default posture.
inline SceneVector defaultPosture(const SceneModel& model) {
  SceneVector q(model.total_dof);
  for (const ChainModel& chain : model.chains) q.segment(chain.dof_offset, chain.dof()) = chain.default_posture;
  return q;
}

}  // namespace cdik::core::testing
