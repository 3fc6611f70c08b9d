#pragma once
// Query helpers for tests and benchmarks: a link-like convex body, a map built from a tree, and FCL's exact
// octree distance as the reference.

#include <fcl/geometry/octree/octree.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <memory>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/fcl_shapes.hpp"
#include "cdik/obstacles/map_builder.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"
#include "support/octomap_fixtures.hpp"

namespace cdik::obstacles::testing {

/// A capsule-like convex hull along z (length between cap centres, radius), as a robot link's hull.
inline std::shared_ptr<fcl::Convexd> linkHull(double length, double radius) {
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 16; ++k) {
    const double angle = 2.0 * M_PI * k / 16.0;
    for (const double z : {-0.5 * length, 0.5 * length}) {
      points.emplace_back(radius * std::cos(angle), radius * std::sin(angle), z);
      const double cap = z + (z > 0 ? 0.7 : -0.7) * radius;
      points.emplace_back(0.7 * radius * std::cos(angle), 0.7 * radius * std::sin(angle), cap);
    }
  }
  points.emplace_back(0, 0, 0.5 * length + radius);
  points.emplace_back(0, 0, -0.5 * length - radius);
  auto hull = core::makeFclConvex(core::computeConvexHull(points));
  hull->computeLocalAABB();
  return hull;
}

/// The map of `tree` given in frame "world" = S, with X_SM from the origin pose; no crop.
inline std::shared_ptr<const BoxField> fieldOf(const octomap::OcTree& tree,
                                               const Eigen::Isometry3d& X_SM = Eigen::Isometry3d::Identity(),
                                               bool binary = true) {
  OctomapMessage message = binary ? binaryMessage(tree) : fullMessage(tree);
  message.origin_position_F = X_SM.translation();
  message.origin_orientation_F = Eigen::Quaterniond(X_SM.linear());
  MapContext context;
  context.frames["world"] = Eigen::Isometry3d::Identity();
  const MapBuildResult built = buildObstacleMap(message, MapBuildOptions{}, context);
  if (!built.field) throw std::runtime_error(built.error);
  return built.field;
}

inline ObstacleSnapshot snapshotOf(std::shared_ptr<const BoxField> field) {
  MapLayer layer;
  layer.field = std::move(field);
  return ObstacleSnapshot({layer}, HitSelection{});
}

/// FCL's exact distance between the octree (placed at X_SM) and the geometry (at X_SG); < 0 when they overlap.
/// libccd by default: FCL's GST_INDEP overestimates convex-box distances (core/distance/gjk_distance.hpp).
inline double fclOctreeDistance(const std::shared_ptr<const octomap::OcTree>& tree, const Eigen::Isometry3d& X_SM,
                                const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                                fcl::GJKSolverType solver = fcl::GST_LIBCCD) {
  fcl::OcTreed octree(tree);
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-9, solver);
  fcl::DistanceResultd result;
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = X_SM.linear();
  X.translation() = X_SM.translation();
  fcl::distance(&octree, X, &geometry, X_SG, request, result);
  return result.min_distance;
}

}  // namespace cdik::obstacles::testing
