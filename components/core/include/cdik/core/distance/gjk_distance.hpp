#pragma once
// The distance between two convex shapes (SupportShape) by GJK with an exact closest-point-of-simplex step
// (Ericson, Real-Time Collision Detection, 5.1), in double precision. cdik's one distance kernel for convex
// pairs; mesh_distance.hpp runs it on a mesh's triangles.
//
// The guarantee, which tests/test_distance_kernel.cpp checks against a reference that shares no code with it
// and the distance benchmark over millions of random and adversarial pairs: for separated shapes, `distance`
// never exceeds the true distance by more than 1e-9 m (it is at most 1e-9 m above the certified lower bound,
// else it is that lower bound) and is within 1e-6 m of it. Every iterate v of GJK is a point of the Minkowski
// difference, so |v| bounds the distance from above; the support point w along -v bounds it from below
// (v.w / |v|); the iteration stops when the two are 1e-12 apart relative to |v|^2, or at a fixed cap.
//
// Why not FCL's: in FCL 0.7 GST_INDEP stops early and overestimates (by 0.1 mm to 3 cm on convex-box pairs in
// the obstacles component's tests, 8.6 mm in the core's), and GST_LIBCCD allocates on every call.
//
// Overlapping (or touching within 1e-9 m) shapes report overlapping = true and distance 0; the penetration
// depth is not computed here. Never allocates or throws. Units: m; every point in the shapes' common frame S.

#include <Eigen/Core>

#include "cdik/core/distance/support_shape.hpp"

namespace cdik::core::distance {

struct GjkResult {
  double distance = 0.0;                            ///< the safe value to use (see above); 0 when overlapping
  double lower_bound = 0.0;                         ///< certified: the true distance is at least this
  double upper_bound = 0.0;                         ///< realised: |p_A_S - p_B_S|, two points of the shapes
  Eigen::Vector3d p_A_S = Eigen::Vector3d::Zero();  ///< nearest point on a (on its margin surface)
  Eigen::Vector3d p_B_S = Eigen::Vector3d::Zero();  ///< nearest point on b
  bool overlapping = false;
  bool converged = false;  ///< the bounds met before the iteration cap
  int iterations = 0;
};

/// Bounds at which the kernel stops and which it reports (see above).
inline constexpr double kGjkAcceptedGap = 1e-9;  ///< m: upper - lower above this reports the lower bound

GjkResult gjkDistance(const SupportShape& a, const SupportShape& b) noexcept;

}  // namespace cdik::core::distance
