#include "cdik/core/distance/support_shape.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <cmath>
#include <limits>

namespace cdik::core::distance {

using Vec = Eigen::Vector3d;

Vec SupportShape::support(const Vec& d_S) const noexcept {
  const Vec d = R_SG.transpose() * d_S;
  Vec s_G = Vec::Zero();
  switch (kind) {
    case Kind::kVertices: {
      double best = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < vertex_count; ++i) {
        const double projection = vertices_G[i].dot(d);
        if (projection > best) {
          best = projection;
          s_G = vertices_G[i];
        }
      }
      break;
    }
    case Kind::kTriangle: {
      const double p0 = triangle_G[0].dot(d);
      const double p1 = triangle_G[1].dot(d);
      const double p2 = triangle_G[2].dot(d);
      s_G = p0 >= p1 ? (p0 >= p2 ? triangle_G[0] : triangle_G[2]) : (p1 >= p2 ? triangle_G[1] : triangle_G[2]);
      break;
    }
    case Kind::kBox:
      for (int i = 0; i < 3; ++i) s_G[i] = d[i] >= 0.0 ? half_extents_G[i] : -half_extents_G[i];
      break;
    case Kind::kCylinder: {
      const double radial = std::hypot(d.x(), d.y());
      if (radial > 0.0) {
        s_G.x() = radius * d.x() / radial;
        s_G.y() = radius * d.y() / radial;
      }
      s_G.z() = d.z() >= 0.0 ? half_length : -half_length;
      break;
    }
    case Kind::kSegment:
      s_G.z() = d.z() >= 0.0 ? half_length : -half_length;
      break;
    case Kind::kPoint:
      break;
  }
  return R_SG * s_G + p_SG;
}

Vec SupportShape::centre() const noexcept {
  switch (kind) {
    case Kind::kVertices:
      return vertex_count > 0 ? Vec(R_SG * vertices_G[0] + p_SG) : p_SG;
    case Kind::kTriangle:
      return R_SG * ((triangle_G[0] + triangle_G[1] + triangle_G[2]) / 3.0) + p_SG;
    default:
      return p_SG;
  }
}

bool hasSupportShape(const fcl::CollisionGeometryd& geometry) noexcept {
  switch (geometry.getNodeType()) {
    case fcl::GEOM_CONVEX:
    case fcl::GEOM_BOX:
    case fcl::GEOM_SPHERE:
    case fcl::GEOM_CYLINDER:
    case fcl::GEOM_CAPSULE:
      return true;
    default:
      return false;
  }
}

bool makeSupportShape(const fcl::CollisionGeometryd& geometry, const Eigen::Isometry3d& X_SG,
                      SupportShape& shape) noexcept {
  shape = SupportShape{};
  shape.R_SG = X_SG.linear();
  shape.p_SG = X_SG.translation();
  switch (geometry.getNodeType()) {
    case fcl::GEOM_CONVEX: {
      const auto& vertices = static_cast<const fcl::Convexd&>(geometry).getVertices();
      shape.kind = SupportShape::Kind::kVertices;
      shape.vertices_G = vertices.data();
      shape.vertex_count = static_cast<int>(vertices.size());
      return true;
    }
    case fcl::GEOM_BOX:
      shape.kind = SupportShape::Kind::kBox;
      shape.half_extents_G = 0.5 * static_cast<const fcl::Boxd&>(geometry).side;
      return true;
    case fcl::GEOM_SPHERE:
      shape.kind = SupportShape::Kind::kPoint;
      shape.margin = static_cast<const fcl::Sphered&>(geometry).radius;
      return true;
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      shape.kind = SupportShape::Kind::kCylinder;
      shape.radius = cylinder.radius;
      shape.half_length = 0.5 * cylinder.lz;
      return true;
    }
    case fcl::GEOM_CAPSULE: {
      const auto& capsule = static_cast<const fcl::Capsuled&>(geometry);
      shape.kind = SupportShape::Kind::kSegment;
      shape.half_length = 0.5 * capsule.lz;
      shape.margin = capsule.radius;
      return true;
    }
    default:
      return false;
  }
}

SupportShape boxShape(const Eigen::Matrix3d& R_SB, const Vec& p_SB, const Vec& half_extents) noexcept {
  SupportShape shape;
  shape.kind = SupportShape::Kind::kBox;
  shape.R_SG = R_SB;
  shape.p_SG = p_SB;
  shape.half_extents_G = half_extents;
  return shape;
}

SupportShape triangleShape(const Vec& a_S, const Vec& b_S, const Vec& c_S) noexcept {
  SupportShape shape;
  shape.kind = SupportShape::Kind::kTriangle;
  shape.triangle_G = {a_S, b_S, c_S};
  return shape;
}

}  // namespace cdik::core::distance
