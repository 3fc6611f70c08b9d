#pragma once
// What a map needs to know about the scene: the frames a map may be given in (by name, their pose in the scene
// frame S) and the region worth keeping (the robots' reach plus a margin). Start-up only; allocates.

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::obstacles {

/// Frame name -> X_SF (pose of F in the scene frame S).
using FrameTable = std::map<std::string, Eigen::Isometry3d>;

/// The frames of a scene: the scene frame (identity), every chain's base as "<chain>/base", the base link's
/// name when no other chain uses the same name (in a bimanual scene both "base_link"s are ambiguous and left
/// out), and the named fixed frames of the scene file. Throws std::invalid_argument when two different poses
/// would get one name.
FrameTable sceneFrameTable(const core::SceneFile& scene, const core::SceneModel& model);

/// A sphere in S; maps are cropped to the union of these.
struct CropSphere {
  Eigen::Vector3d center_S = Eigen::Vector3d::Zero();  ///< m
  double radius = 0.0;                                 ///< m
};

/// Per chain, a sphere about its base that contains every collision body of the chain at every joint
/// position (sum of the joint offsets, prismatic strokes and the farthest body's bounding sphere), grown by
/// `margin` (m). The margin must be at least the loop's clearance + detection margin, or boxes the loop could
/// reach would be cropped away.
std::vector<CropSphere> robotReachSpheres(const core::SceneModel& model, double margin);

}  // namespace cdik::obstacles
