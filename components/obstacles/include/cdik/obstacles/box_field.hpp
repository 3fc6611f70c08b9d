#pragma once
// The collision representation of one map: its merged occupied boxes, axis-aligned in the map frame M, in a
// bounding-volume tree (a flat array, built once on the worker), and the loop's query against a robot body.
//
// The query (called in the 125 Hz loop, so it neither allocates, locks nor throws):
//  1. walks the tree, pruning by a lower bound on the body-box distance: the largest of the bounding sphere's,
//     the body's exact axis-aligned box's (in M) and its oriented box's separating-axis bounds;
//  2. takes the boxes whose bound is within `max_distance` in order of the bound, and measures each exactly
//     (core/distance/gjk_distance.hpp: FCL 0.7's allocation-free GJK overestimates these distances), stopping when the
//     bound passes the farthest hit kept;
//  3. an overlapping box gets its depth from the separating axes of the box (the body's extent in M): the
//     push-out is along the box face of least overlap, an upper bound of the true depth along a direction that
//     does separate; libccd's signed distance is never used (its EPA asserts in FCL 0.7).
// Hits go into a HitSet that keeps the few nearest *distinct* contacts (different normal or point): at a voxel
// edge or in a concave corner the solver then sees every face the body is near at once, so the active
// constraint does not flip from one voxel to its neighbour between cycles.
//
// Frames: S scene, M map (the octree's origin), G the robot geometry. Units: m.

#include <fcl/geometry/collision_geometry.h>
#include <fcl/narrowphase/distance_request.h>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "cdik/core/distance/support_shape.hpp"
#include "cdik/core/dynamic_obstacles.hpp"

namespace cdik::obstacles {

/// An occupied box, axis-aligned in M.
struct MapBox {
  Eigen::Vector3d center_M = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d half_M = Eigen::Vector3d::Zero();    ///< half edge lengths, m
};

/// When two hits count as the same contact (only the nearer is kept).
struct HitSelection {
  double same_normal_angle = 0.0873;  ///< rad (5 deg): normals closer than this ...
  double same_point_distance = 0.01;  ///< m: ... and robot-side points closer than this are one contact
};

/// The hits of one body query: at most `capacity` distinct contacts, the nearest ones. Caller-owned storage.
class HitSet {
 public:
  HitSet(core::ObstacleHit* storage, int capacity, const HitSelection& selection);

  /// Keeps `hit` if it is among the nearest distinct contacts; a near-duplicate replaces a farther twin.
  void offer(const core::ObstacleHit& hit);
  int count() const { return count_; }
  bool full() const { return count_ >= capacity_; }
  /// The distance of the farthest kept hit (the bound a new hit must beat once full), m.
  double farthest() const;

 private:
  core::ObstacleHit* hits_;
  int capacity_;
  int count_ = 0;
  double same_normal_cos_;
  double same_point_distance_sq_;
};

/// A robot body prepared for queries against one map (everything in M).
struct BodyInMap {
  const fcl::CollisionGeometryd* geometry = nullptr;
  fcl::Transform3d X_MG;
  Eigen::Vector3d sphere_center_M;
  double sphere_radius = 0.0;
  Eigen::Vector3d aabb_min_M;  ///< the body's axis-aligned bounds in M (exact for convex hulls)
  Eigen::Vector3d aabb_max_M;
  Eigen::Vector3d obb_center_M;  ///< its local bounding box, oriented
  Eigen::Matrix3d obb_axes_M;    ///< columns: the geometry's axes in M
  Eigen::Vector3d obb_half;
  bool obb_valid = false;
  bool exact_gjk = false;                ///< the core's GJK handles the geometry (else FCL's GJK)
  core::distance::SupportShape shape_M;  ///< the geometry at X_MG, when exact_gjk

  /// X_MS: pose of S in M. Scans a convex hull's vertices once for its exact bounds in M.
  static BodyInMap make(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                        const Eigen::Vector3d& p_SoCenter_S, double radius, const Eigen::Isometry3d& X_MS) noexcept;
};

class BoxField {
 public:
  /// Builds the tree (allocates; worker thread). `X_SM`: the map in the scene. `resolution`: the voxel edge, m.
  BoxField(std::vector<MapBox> boxes_M, const Eigen::Isometry3d& X_SM, double resolution);

  /// Adds every box within `max_distance` (m) of `body` to `hits`, and lowers `nearest` (m) to the smallest
  /// distance measured, or to a lower bound (> max_distance) of the boxes pruned. Never allocates or throws.
  void query(const BodyInMap& body, double max_distance, HitSet& hits, double& nearest) const noexcept;

  const Eigen::Isometry3d& X_SM() const { return X_SM_; }
  const Eigen::Isometry3d& X_MS() const { return X_MS_; }
  double resolution() const { return resolution_; }
  /// The boxes, in tree order.
  const std::vector<MapBox>& boxes() const { return boxes_; }

  /// Capacity of the per-query candidate list (boxes within max_distance by their bound); beyond it (a body
  /// inside a dense cloud of voxels) the candidates with the largest bound are dropped, their bound still
  /// lowering `nearest`.
  static constexpr int kMaxCandidates = 256;

 private:
  struct Node {
    Eigen::Vector3d min_M;
    Eigen::Vector3d max_M;
    std::int32_t first = 0;  ///< leaf: first box; inner: index of the right child (the left one follows)
    std::int32_t count = 0;  ///< leaf: number of boxes; inner: 0
  };
  /// Builds the subtree over boxes_[begin, end) (reordered in place); returns its node index.
  int build(int begin, int end, int depth);

  std::vector<MapBox> boxes_;
  std::vector<Node> nodes_;
  Eigen::Isometry3d X_SM_;
  Eigen::Isometry3d X_MS_;
  double resolution_;
  fcl::DistanceRequestd request_;  ///< GJK (GST_INDEP), nearest points, no signed distance: built once
};

}  // namespace cdik::obstacles
