#pragma once
// The interface through which obstacles that change at run time (an OctoMap snapshot, for one) give the
// constrained-dynamics solver contacts, exactly as static obstacles do.

#include <fcl/geometry/collision_geometry.h>
#include <fcl/math/geometry.h>
#include <Eigen/Core>

namespace cdik::core {

/// The nearest point pair between a robot body and one obstacle of a source. Frame: scene S.
struct ObstacleHit {
  double distance = 0.0;     ///< signed distance, m
  Eigen::Vector3d p_SoA_S;   ///< nearest point on the robot body
  Eigen::Vector3d p_SoB_S;   ///< nearest point on the obstacle
  Eigen::Vector3d normal_S;  ///< unit normal pushing the robot body away from the obstacle
};

class DynamicObstacleSource {
 public:
  virtual ~DynamicObstacleSource() = default;

  /// Writes at most `max_hits` hits with distance <= `max_distance` between `geometry` (placed at X_SG,
  /// enclosed by the sphere (p_SoCenter_S, radius)) and this source's obstacles, and returns how many.
  /// `nearest_distance` receives the smallest distance found (or a lower bound > max_distance if none).
  /// Called from the real-time loop: must not allocate, lock or throw.
  virtual int closestObstacles(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                               const Eigen::Vector3d& p_SoCenter_S, double radius, double max_distance,
                               ObstacleHit* hits, int max_hits, double& nearest_distance) const noexcept = 0;
};

}  // namespace cdik::core
