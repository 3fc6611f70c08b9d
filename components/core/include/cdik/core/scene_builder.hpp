#pragma once
// Builds the immutable SceneModel from a SceneSpec (what a scene file says): URDF chains through urdfdom,
// link meshes turned into convex hulls, obstacles as primitives or non-convex meshes, and the pair list.
// Start-up only: throws std::runtime_error / std::invalid_argument with a message naming what is wrong.

#include <Eigen/Geometry>

#include <string>
#include <utility>
#include <vector>

#include "cdik/core/scene_model.hpp"

namespace cdik::core {

struct ShapeSpec {
  enum class Type { kBox, kSphere, kCylinder, kMesh };
  Type type = Type::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< full edge lengths, m
  double radius = 0.0;                                 ///< sphere, cylinder, m
  double length = 0.0;                                 ///< cylinder along its z axis, m
  std::string mesh_uri;                                ///< package://, file:// or a path
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  bool convex_hull = false;  ///< meshes: use their convex hull instead of the (non-convex) triangle mesh
};

struct ObstacleSpec {
  std::string name;
  ShapeSpec shape;
  Eigen::Isometry3d X_SG = Eigen::Isometry3d::Identity();  ///< the shape in the scene frame
};

/// A shape rigidly fixed to a link (a gripper, a grasped object). Always used as its convex hull.
struct AttachedShapeSpec {
  std::string name;
  std::string chain;
  std::string link;  ///< URDF link name on the chain
  ShapeSpec shape;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
};

struct ChainSpec {
  std::string name;
  std::string urdf_xml;       ///< the URDF text
  std::string urdf_base_dir;  ///< relative mesh paths are resolved against this folder
  std::string base_link;      ///< empty: the URDF's root link
  std::string tool_link;      ///< the link whose frame (times X_LT_offset) is the tool
  Eigen::Isometry3d X_LT_offset = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_SB = Eigen::Isometry3d::Identity();  ///< the base link in the scene
  std::vector<double> default_posture;                     ///< rad; empty: the middle of the limits
  double acceleration_limit = 10.0;                        ///< rad/s^2, for joints the URDF gives none
  int max_hull_vertices = 64;                              ///< link hulls are reduced to this many vertices
};

struct SceneSpec {
  std::vector<ChainSpec> chains;
  std::vector<ObstacleSpec> obstacles;
  std::vector<AttachedShapeSpec> attached;
  /// Pairs never checked, by body name prefix "<chain>/<link>" (either order).
  std::vector<std::pair<std::string, std::string>> allowed_collisions;
  bool self_collision = true;   ///< link-link pairs inside a chain (adjacent links are always skipped)
  bool chain_collision = true;  ///< pairs between chains
  int attachment_slots = 2;     ///< empty slots per chain for shapes attached at run time (attachShape())
};

SceneModel buildScene(const SceneSpec& spec);

/// A shape as an FCL geometry; `use_hull` forces a convex hull for meshes. `base_dir` resolves relative URIs.
std::shared_ptr<const fcl::CollisionGeometryd> makeShapeGeometry(const ShapeSpec& shape, const std::string& base_dir,
                                                                 bool use_hull, int max_hull_vertices,
                                                                 Eigen::Vector3d& p_GoCenter_G, double& radius);

}  // namespace cdik::core
