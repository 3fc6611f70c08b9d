#pragma once
// The distance between two placed FCL geometries of a cdik scene: a robot body (a convex shape) and an
// obstacle or another robot body (a convex shape or an OBBRSS triangle mesh). Dispatches to gjk_distance.hpp
// or mesh_distance.hpp and has their guarantee: never above the true distance by more than 1e-9 m, within
// 1e-6 m of it. Allocation-free. Units: m; points in S.

#include <fcl/geometry/collision_geometry.h>

#include <Eigen/Geometry>

namespace cdik::core::distance {

struct PairDistanceResult {
  double distance = 0.0;  ///< 0 when overlapping; past `cutoff` possibly a lower bound (then exact = false)
  Eigen::Vector3d p_A_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B_S = Eigen::Vector3d::Zero();
  bool overlapping = false;
  bool exact = true;
};

/// True when pairDistance handles the pair: `a` a convex shape (hasSupportShape), `b` one too or an OBBRSS
/// triangle mesh.
bool supportsPairDistance(const fcl::CollisionGeometryd& a, const fcl::CollisionGeometryd& b) noexcept;

/// Distance of `a` at X_SA (bounding sphere: centre_a_S, radius_a) to `b` at X_SB. Mesh triangles farther than
/// `cutoff` are not searched. Requires supportsPairDistance(a, b).
PairDistanceResult pairDistance(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_SA,
                                const Eigen::Vector3d& centre_a_S, double radius_a, const fcl::CollisionGeometryd& b,
                                const Eigen::Isometry3d& X_SB, double cutoff) noexcept;

/// True when `b` is a triangle mesh (pairDistance walks its BVH): a non-convex shape, whose nearest point may
/// be one of several (furtherMeshFeatures).
bool isTriangleMesh(const fcl::CollisionGeometryd& b) noexcept;

/// For a triangle mesh `b`: the nearest points of up to `max_features` further features within `cutoff`, each
/// on triangles whose nearest-point direction (b to a) makes more than acos(max_cos) with `primary_direction`
/// and with every feature found before it (nearest first). Returns how many were written to `features`.
int furtherMeshFeatures(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_SA,
                        const Eigen::Vector3d& centre_a_S, double radius_a, const fcl::CollisionGeometryd& b,
                        const Eigen::Isometry3d& X_SB, double cutoff, const Eigen::Vector3d& primary_direction,
                        double max_cos, PairDistanceResult* features, int max_features) noexcept;

}  // namespace cdik::core::distance
