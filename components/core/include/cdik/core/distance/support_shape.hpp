#pragma once
// A convex shape seen through its support mapping, placed in a common frame S: what the GJK distance needs of
// it. Built from the FCL geometries cdik uses (convex hulls, boxes, spheres, cylinders, capsules) and from one
// triangle of a mesh. A sphere or capsule is its core (a point, a segment) plus a margin, so that the GJK runs
// on the core and the rounded surface stays exact. Allocation-free; the shape refers to the hull's vertices,
// which must outlive it. Units: m.

#include <fcl/geometry/collision_geometry.h>
#include <Eigen/Geometry>

#include <array>

namespace cdik::core::distance {

struct SupportShape {
  enum class Kind { kVertices, kTriangle, kBox, kCylinder, kSegment, kPoint };

  Kind kind = Kind::kPoint;
  const Eigen::Vector3d* vertices_G = nullptr;  ///< kVertices: a hull's vertices, in G
  int vertex_count = 0;
  std::array<Eigen::Vector3d, 3> triangle_G{};               ///< kTriangle
  Eigen::Vector3d half_extents_G = Eigen::Vector3d::Zero();  ///< kBox: half side lengths along G's axes
  double radius = 0.0;                                       ///< kCylinder: radius about G's z axis
  double half_length = 0.0;                                  ///< kCylinder, kSegment: half length along G's z axis
  double margin = 0.0;                                       ///< sphere or capsule radius added around the core
  Eigen::Matrix3d R_SG = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_SG = Eigen::Vector3d::Zero();

  /// The core's point farthest along d_S (need not be unit), in S. The margin is not included.
  Eigen::Vector3d support(const Eigen::Vector3d& d_S) const noexcept;
  /// A point inside the core, in S (where the GJK starts from).
  Eigen::Vector3d centre() const noexcept;
};

/// True for the geometries a SupportShape can be made from: fcl::Convex, Box, Sphere, Cylinder, Capsule.
bool hasSupportShape(const fcl::CollisionGeometryd& geometry) noexcept;

/// `geometry` placed at X_SG. Returns false (and leaves `shape` a point) when !hasSupportShape(geometry).
bool makeSupportShape(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& X_SG,
                      SupportShape& shape) noexcept;

/// An oriented box: centre p_SB, axes the columns of R_SB, half extents along them.
SupportShape boxShape(const Eigen::Matrix3d& R_SB, const Eigen::Vector3d& p_SB,
                      const Eigen::Vector3d& half_extents) noexcept;

/// A triangle with vertices given in S.
SupportShape triangleShape(const Eigen::Vector3d& a_S, const Eigen::Vector3d& b_S, const Eigen::Vector3d& c_S) noexcept;

}  // namespace cdik::core::distance
