#pragma once
// Enclosing capsules of collision geometries: the broadphase bound of the loop. Robot links are long
// (a UR10e upper arm is 0.6 m), so enclosing spheres would let almost every link-link pair through; a capsule
// around the principal axis hugs them, and capsule-capsule distance is a cheap closed form.

#include <fcl/geometry/collision_geometry.h>
#include <Eigen/Core>

namespace cdik::core {

/// The segment [p_GoA_G, p_GoB_G] (in the geometry frame G) swept by a sphere of `radius` (m).
struct Capsule {
  Eigen::Vector3d p_GoA_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_GoB_G = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A capsule that contains the geometry (convex, box, sphere, cylinder or triangle mesh), along its principal
/// axis. Throws std::invalid_argument for other geometry types (start-up only).
Capsule enclosingCapsule(const fcl::CollisionGeometryd& geometry);

/// Distance between segments [a0, a1] and [b0, b1] (any frame, same for both). Allocation-free.
double segmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                       const Eigen::Vector3d& b1);

}  // namespace cdik::core
