#pragma once
// Exact distance between a robot body (a convex shape) and an axis-aligned box, by GJK with an exact
// closest-point-of-simplex step (Ericson, Real-Time Collision Detection, 5.1), in double precision.
//
// Why not FCL's: in FCL 0.7 both solvers fail on this pair. GST_INDEP stops early and reports distances that
// are too large (by 0.1 mm to 3 cm against libccd in this component's tests, in either argument order); a
// too-large distance is unsafe. GST_LIBCCD is right in those cases but allocates on every call (it wraps both
// shapes in new objects). This one allocates nothing, scans the hull's vertices for its support, and stops only
// when the GJK gap (|v|^2 - v.w, an upper bound of d^2 error terms) is below 1e-12 of |v|^2, or at a fixed
// iteration cap, after which its result is still an upper bound within that gap.
//
// Frames: M the box's (map) frame, G the body's; X_MG places the body in M. Units: m.

#include <fcl/geometry/collision_geometry.h>
#include <Eigen/Geometry>

namespace cdik::obstacles {

struct ConvexBoxResult {
  double distance = 0.0;  ///< > 0 apart; 0 when they touch or overlap (then the points are meaningless)
  Eigen::Vector3d p_body_M = Eigen::Vector3d::Zero();  ///< nearest point on the body
  Eigen::Vector3d p_box_M = Eigen::Vector3d::Zero();   ///< nearest point on the box
  int iterations = 0;
};

/// True for the geometry types convexBoxDistance handles: fcl::Convex, Box, Sphere, Cylinder.
bool supportsConvexBoxDistance(const fcl::CollisionGeometryd& geometry);

/// The distance of `geometry` at X_MG to the box [center - half, center + half] (axis-aligned in M).
/// Never allocates or throws. `geometry` must satisfy supportsConvexBoxDistance.
ConvexBoxResult convexBoxDistance(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& X_MG,
                                  const Eigen::Vector3d& box_center_M, const Eigen::Vector3d& box_half_M) noexcept;

}  // namespace cdik::obstacles
