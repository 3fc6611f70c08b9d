#pragma once
// The distance between a convex shape and a triangle mesh (FCL's OBBRSS BVH of a possibly non-convex
// obstacle), with gjk_distance.hpp's guarantee: the tree is walked depth first, nearer child first, a node
// skipped only when a certified lower bound of the shape's distance to its box (bounding sphere against the
// box, then GJK against the box) is no smaller than the best triangle distance found. Allocation-free: the
// walk keeps a fixed stack; a subtree that does not fit on it is not searched and its lower bound is reported
// instead (exact = false), so the result never overestimates. Units: m; points in S.

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>

#include <Eigen/Geometry>

#include "cdik/core/distance/support_shape.hpp"

namespace cdik::core::distance {

struct MeshDistanceResult {
  double distance = 0.0;  ///< 0 when the shape overlaps a triangle; beyond `cutoff` a lower bound above it
  Eigen::Vector3d p_A_S = Eigen::Vector3d::Zero();  ///< nearest point on the shape
  Eigen::Vector3d p_B_S = Eigen::Vector3d::Zero();  ///< nearest point on the mesh
  int triangle = -1;                                ///< the nearest triangle's index in the model
  bool overlapping = false;
  bool exact = true;  ///< false when a subtree's lower bound stood in for its triangles (stack full)
  int nodes_visited = 0;
};

/// Restricts the search to another feature of a non-convex mesh than those found: a triangle counts only when
/// the direction of its nearest points (mesh to shape, unit) makes more than acos(max_cos) with each of
/// `directions`. In a concave corner the nearest point of each wall is such a feature; on one flat wall, or
/// at a convex edge, the triangles' nearest points share a direction and are one feature.
struct FeatureFilter {
  const Eigen::Vector3d* directions = nullptr;
  int count = 0;
  double max_cos = 1.0;
};

/// Distance of `shape` (bounding sphere: centre_S, radius) to `mesh` placed at X_SM. Subtrees farther than
/// `cutoff` are not searched: a mesh beyond it reports a lower bound above it (triangle -1), or +inf if empty.
/// With a filter: the nearest of the triangles it admits (the same guarantee among them).
MeshDistanceResult meshDistance(const SupportShape& shape, const Eigen::Vector3d& centre_S, double radius,
                                const fcl::BVHModel<fcl::OBBRSSd>& mesh, const Eigen::Isometry3d& X_SM, double cutoff,
                                const FeatureFilter* filter = nullptr) noexcept;

}  // namespace cdik::core::distance
