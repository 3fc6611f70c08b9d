#pragma once
// The markers of /cdik/markers (visualization_msgs/MarkerArray), built from the scene and one VisualSnapshot.
// Namespaces (each refreshed whole: a DELETEALL of the namespace, then its markers):
//   obstacles  the scene's primitives and meshes, in the scene frame
//   octomap    the OctoMap boxes the loop avoids, one CUBE_LIST per map and box size, in the map's pose
//   contacts   an arrow per contact from the obstacle's nearest point to the link's, coloured by distance / rho_0:
//              red at or inside the clearance, through yellow to green at twice it
//   distances  the contact's distance in mm beside its arrow
//   targets    per chain a sphere at the tool (green), one at the operator's target (blue), a line between
// Every marker is in the scene frame S (header.frame_id) and stamped with the snapshot's command stamp.

#include <cstdint>
#include <string>
#include <vector>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/node/control_loop.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"
#include "visualization_msgs/msg/MarkerArray.h"
#include "visualization_msgs_humble/msg/MarkerArray.h"

namespace cdik::node::visual_markers {

/// Marker types and actions (visualization_msgs/Marker's constants; constants are not on the wire).
enum Type : std::int32_t {
  kArrow = 0,
  kCube = 1,
  kSphere = 2,
  kCylinder = 3,
  kLineList = 5,
  kCubeList = 6,
  kTextViewFacing = 9,
  kMeshResource = 10
};
enum Action : std::int32_t { kAdd = 0, kDeleteAll = 3 };

/// The scene's static obstacles; a mesh whose file cannot be found is left out (its name is returned).
std::vector<std::string> addObstacles(const core::SceneFile& scene, const std::string& frame, std::int64_t stamp_ns,
                                      visualization_msgs::msg::dds_::MarkerArray_& markers);
/// The maps' boxes, at most `max_boxes` (nearest to the scene origin first when there are more); returns how
/// many were drawn.
std::size_t addMapBoxes(const std::vector<obstacles::MapLayer>& layers, std::size_t max_boxes, const std::string& frame,
                        std::int64_t stamp_ns, visualization_msgs::msg::dds_::MarkerArray_& markers);
void addContacts(const VisualSnapshot& snapshot, const std::string& frame,
                 visualization_msgs::msg::dds_::MarkerArray_& markers);
void addTargets(const VisualSnapshot& snapshot, const std::string& frame,
                visualization_msgs::msg::dds_::MarkerArray_& markers);

/// The colour of a contact at `distance` for clearance `rho0` (both m): r, g, b in [0, 1].
std::array<float, 3> closenessColour(double distance, double rho0);

/// Humble's layout of the same markers (Iron's texture and mesh_file fields dropped).
void toHumble(const visualization_msgs::msg::dds_::MarkerArray_& markers,
              visualization_msgs_humble::msg::dds_::MarkerArray_& humble);

}  // namespace cdik::node::visual_markers
