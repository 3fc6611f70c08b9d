#pragma once
// The scene's minimum distances measured by the reference (reference_distance.hpp) instead of the core's
// kernel: the independent figure that cdik-table1, cdik-track and the tests print beside the controller's own.
// Placements come from the core (its forward kinematics, tested on its own against reference kinematics);
// the distances share no code with core/distance. Slow (brute force, pairs culled by bounding spheres):
// offline tools and tests only. Frames: S the scene frame. Units: m.

#include <fcl/geometry/collision_geometry.h>

#include <array>
#include <limits>
#include <vector>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/reference/reference_distance.hpp"

namespace cdik::reference {

/// A collision geometry as the reference takes it, in its own frame G.
struct ReferenceShape {
  enum class Kind { kPolytope, kSphere, kCylinder, kMesh, kUnsupported };
  Kind kind = Kind::kUnsupported;
  Polytope polytope;  ///< kPolytope (a hull or a box) and kMesh (its triangles), in G
  double radius = 0.0;
  double half_length = 0.0;
};

ReferenceShape referenceShape(const fcl::CollisionGeometryd& geometry);

/// Distance of two placed shapes; not certified when they overlap or the pair of kinds is not covered (a
/// sphere, cylinder or mesh against anything but a polytope).
Answer shapeDistance(const ReferenceShape& a, const Eigen::Isometry3d& X_SA, const ReferenceShape& b,
                     const Eigen::Isometry3d& X_SB, bool& covered);

struct SceneDistance {
  static constexpr double kFar = std::numeric_limits<double>::infinity();
  std::array<double, core::kMaxChains> min_distance;       ///< per chain, to the static obstacles
  std::array<double, core::kMaxChains> min_self_distance;  ///< per chain, to other links (same or other chain)
  /// Figures beside the chains', on request (each prunes fewer pairs: slower).
  static constexpr unsigned kPerChain = 0;
  static constexpr unsigned kBetweenChains = 1;  ///< min_chain_distance
  static constexpr unsigned kPerObstacle = 2;    ///< min_obstacle_distance
  double min_chain_distance = kFar;              ///< between links of different chains
  std::vector<double> min_obstacle_distance;     ///< per obstacle of the model, to any link
  int closest_pair = -1;                         ///< index into SceneModel::pairs of the smallest obstacle distance
  int uncovered_pairs = 0;                       ///< pairs the reference cannot measure (see shapeDistance), left out
  int overlapping_pairs = 0;                     ///< pairs measured as overlapping (their distance counts as 0)
  SceneDistance() {
    min_distance.fill(kFar);
    min_self_distance.fill(kFar);
  }
};

class SceneReference {
 public:
  explicit SceneReference(const core::SceneModel& model);
  /// Every pair of the model at the placements `placed` holds (after step() or core::sceneMinimumDistance),
  /// adjacent links of a chain excepted as the core excepts them. Bodies changed by attachShape are left out.
  /// `figures`: SceneDistance::kBetweenChains and / or kPerObstacle beside the per-chain figures.
  SceneDistance measure(const core::SceneModel& model, const core::Workspace& placed,
                        unsigned figures = SceneDistance::kPerChain) const;

 private:
  std::vector<ReferenceShape> robot_shapes_;
  std::vector<ReferenceShape> obstacle_shapes_;
};

}  // namespace cdik::reference
