#include "cdik/core/bounding_capsule.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cdik::core {
namespace {

/// Points whose convex hull contains the geometry.
std::vector<Eigen::Vector3d> hullPoints(const fcl::CollisionGeometryd& geometry) {
  std::vector<Eigen::Vector3d> points;
  switch (geometry.getNodeType()) {
    case fcl::GEOM_CONVEX:
      return static_cast<const fcl::Convexd&>(geometry).getVertices();
    case fcl::GEOM_BOX: {
      const Eigen::Vector3d half = 0.5 * static_cast<const fcl::Boxd&>(geometry).side;
      for (int i = 0; i < 8; ++i) {
        points.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                            (i & 4) ? half.z() : -half.z());
      }
      return points;
    }
    case fcl::GEOM_SPHERE:
      return {Eigen::Vector3d::Zero()};  // the radius is added below
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      // A square around each end circle contains it: the capsule radius then covers the circle.
      for (const double z : {-0.5 * cylinder.lz, 0.5 * cylinder.lz}) {
        for (const double x : {-cylinder.radius, cylinder.radius}) {
          for (const double y : {-cylinder.radius, cylinder.radius}) points.emplace_back(x, y, z);
        }
      }
      return points;
    }
    default:
      break;
  }
  if (geometry.getObjectType() == fcl::OT_BVH) {
    const auto& mesh = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(geometry);
    points.assign(mesh.vertices, mesh.vertices + mesh.num_vertices);
    return points;
  }
  throw std::invalid_argument("no enclosing capsule for this FCL geometry type");
}

}  // namespace

Capsule enclosingCapsule(const fcl::CollisionGeometryd& geometry) {
  const std::vector<Eigen::Vector3d> points = hullPoints(geometry);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  const Eigen::Vector3d axis = eigen.eigenvectors().col(2);  // the largest spread
  // Radius: the largest distance from the axis line; then the segment is shortened at each end as far as the
  // end caps (hemispheres of that radius) still contain every point.
  double radius = 0.0;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d r = p - mean;
    radius = std::max(radius, (r - r.dot(axis) * axis).norm());
  }
  double low = std::numeric_limits<double>::infinity(), high = -low;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d r = p - mean;
    const double along = r.dot(axis);
    const double off_axis = (r - along * axis).norm();
    const double cap = std::sqrt(std::max(0.0, radius * radius - off_axis * off_axis));
    low = std::min(low, along + cap);
    high = std::max(high, along - cap);
  }
  if (low > high) low = high = 0.5 * (low + high);
  Capsule capsule;
  capsule.p_GoA_G = mean + low * axis;
  capsule.p_GoB_G = mean + high * axis;
  capsule.radius = radius * (1.0 + 1e-9) + 1e-9;
  if (geometry.getNodeType() == fcl::GEOM_SPHERE) capsule.radius = static_cast<const fcl::Sphered&>(geometry).radius;
  return capsule;
}

double segmentDistance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                       const Eigen::Vector3d& b1) {
  // Closest points of two segments, clamped parameters (the classic closed form).
  const Eigen::Vector3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kTiny && e <= kTiny) return r.norm();
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kTiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denominator = a * e - b * b;
      s = denominator > kTiny ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((a0 + s * d1) - (b0 + t * d2)).norm();
}

}  // namespace cdik::core
