#pragma once
// A reference for the distance kernel (core/distance) that shares no code with it: brute force over feature
// pairs (vertex-triangle, edge-edge, and for a cylinder vertex-solid, edge-solid by a 1-D convex search and
// face-support), every answer certified by a separating slab. Slow: for tests, benchmarks and the offline tools
//
// The certificate: with p_A on A, p_B on B and n = (p_B - p_A) / |p_B - p_A|, the slab between A's support
// plane along n and B's along -n separates them, so the true distance lies in [slab width, |p_B - p_A|]; an
// answer is certified when that interval is at most 1e-8 m wide. A pair whose nearest features do not certify
// overlaps (or the reference is wrong: the tests count such a pair as disputed when the kernel reports a
// distance). Frame: S for every point. Units: m.

#include <fcl/geometry/shape/convex.h>

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace cdik::reference {

struct Polytope {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

struct Cylinder {  ///< axis: R.col(2), centre p
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double half_length = 0.0;
};

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

struct Answer {
  double distance = 0.0;     ///< |p_B - p_A|: the true distance is at most this
  double lower_bound = 0.0;  ///< the slab's width: the true distance is at least this
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();
  bool certified = false;  ///< separated, with the certificate above
};

Polytope placed(const fcl::Convexd& convex, const Eigen::Isometry3d& X_SG);
Polytope boxPolytope(const Eigen::Isometry3d& X_SB, const Eigen::Vector3d& half_extents);
Polytope trianglePolytope(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);

Answer distance(const Polytope& A, const Polytope& B);
Answer distance(const Polytope& A, const Sphere& B);
Answer distance(const Polytope& A, const Cylinder& B);
/// A against each triangle of B (a non-convex mesh): the nearest certified answer; uncertified if any
/// triangle overlaps A.
Answer meshDistance(const Polytope& A, const Polytope& mesh_B);

}  // namespace cdik::reference
