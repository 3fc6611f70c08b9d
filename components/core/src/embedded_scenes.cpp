// The scenes compiled into cdik, written by the project (see README.md, "Scene files").
#include <stdexcept>
#include <string>
#include <vector>

#include "cdik/core/scene_file.hpp"

namespace cdik::core {
namespace {

// The paper's simulation (Section III-A): a UR10e on an elevated base, and a 36 x 24 x 36 cm box centred at
// (0, -0.8, 0) in the robot base frame, which is also the scene frame.
const char* const kUr10eBox = R"yaml(
scene_frame: world
robots:
  - name: arm
    urdf: embedded:ur10e
    base_link: base_link
    tool_link: tool0
    default_posture: [-1.5708, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
    acceleration_limit: 12.0
obstacles:
  - name: box
    box: [0.36, 0.24, 0.36]
    pose: {xyz: [0.0, -0.8, 0.0]}
  - name: pedestal
    cylinder: {radius: 0.12, length: 0.8}
    pose: {xyz: [0.0, 0.0, -0.401]}
allowed_collisions:
  - [arm/base_link_inertia, pedestal]
parameters:
  clearance: 0.010
  horizon: 0.2
  loop_rate: 125
)yaml";

// The paper's teleoperation platform (Section III-B): two UR5 on a shared base, simple gripper shapes on
// their flanges, a central box and two side boxes.
const char* const kBimanualUr5 = R"yaml(
scene_frame: world
robots:
  - name: left
    urdf: embedded:ur5
    base: {xyz: [0.0, 0.35, 0.0], rpy: [0.0, 0.0, 0.0]}
    base_link: base_link
    tool_link: tool0
    default_posture: [-0.5, -1.9, 1.9, -1.57, -1.57, 0.0]
    acceleration_limit: 12.0
  - name: right
    urdf: embedded:ur5
    base: {xyz: [0.0, -0.35, 0.0], rpy: [0.0, 0.0, 0.0]}
    base_link: base_link
    tool_link: tool0
    default_posture: [0.5, -1.25, 1.9, -2.2, -1.57, 0.0]
    acceleration_limit: 12.0
attached:
  - name: gripper
    chain: left
    link: tool0
    box: [0.09, 0.06, 0.14]
    pose: {xyz: [0.0, 0.0, 0.072]}
  - name: gripper
    chain: right
    link: tool0
    box: [0.09, 0.06, 0.14]
    pose: {xyz: [0.0, 0.0, 0.072]}
obstacles:
  - name: central_box
    box: [0.30, 0.30, 0.15]
    pose: {xyz: [0.55, 0.0, -0.20]}
  - name: left_box
    box: [0.25, 0.25, 0.15]
    pose: {xyz: [0.35, 0.65, -0.20]}
  - name: right_box
    box: [0.25, 0.25, 0.15]
    pose: {xyz: [0.35, -0.65, -0.20]}
  - name: table
    box: [1.6, 2.0, 0.04]
    pose: {xyz: [0.3, 0.0, -0.30]}
allowed_collisions:
  - [left/wrist_3_link, left/tool0/gripper]
  - [right/wrist_3_link, right/tool0/gripper]
parameters:
  clearance: 0.010
  horizon: 0.2
  loop_rate: 125
)yaml";

}  // namespace

std::vector<std::string> embeddedSceneNames() {
  return {"ur10e_box", "bimanual_ur5"};
}

std::string embeddedSceneYaml(const std::string& name) {
  if (name == "ur10e_box") return kUr10eBox;
  if (name == "bimanual_ur5") return kBimanualUr5;
  throw std::invalid_argument("no embedded scene '" + name + "'");
}

}  // namespace cdik::core
