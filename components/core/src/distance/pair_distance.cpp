#include "cdik/core/distance/pair_distance.hpp"

#include <array>

#include "cdik/core/distance/gjk_distance.hpp"
#include "cdik/core/distance/mesh_distance.hpp"
#include "cdik/core/distance/support_shape.hpp"

namespace cdik::core::distance {
namespace {

bool isOBBRSSMesh(const fcl::CollisionGeometryd& geometry) {
  return geometry.getObjectType() == fcl::OT_BVH && geometry.getNodeType() == fcl::BV_OBBRSS;
}

}  // namespace

bool supportsPairDistance(const fcl::CollisionGeometryd& a, const fcl::CollisionGeometryd& b) noexcept {
  return hasSupportShape(a) && (hasSupportShape(b) || isOBBRSSMesh(b));
}

PairDistanceResult pairDistance(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_SA,
                                const Eigen::Vector3d& centre_a_S, double radius_a, const fcl::CollisionGeometryd& b,
                                const Eigen::Isometry3d& X_SB, double cutoff) noexcept {
  PairDistanceResult out;
  SupportShape shape_a;
  makeSupportShape(a, X_SA, shape_a);
  SupportShape shape_b;
  if (makeSupportShape(b, X_SB, shape_b)) {
    const GjkResult d = gjkDistance(shape_a, shape_b);
    out.distance = d.distance;
    out.p_A_S = d.p_A_S;
    out.p_B_S = d.p_B_S;
    out.overlapping = d.overlapping;
    out.exact = d.converged;
    return out;
  }
  const MeshDistanceResult d =
      meshDistance(shape_a, centre_a_S, radius_a, static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(b), X_SB, cutoff);
  out.distance = d.distance;
  out.p_A_S = d.p_A_S;
  out.p_B_S = d.p_B_S;
  out.overlapping = d.overlapping;
  out.exact = d.exact && d.triangle >= 0;
  return out;
}

bool isTriangleMesh(const fcl::CollisionGeometryd& b) noexcept {
  return isOBBRSSMesh(b);
}

int furtherMeshFeatures(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& X_SA,
                        const Eigen::Vector3d& centre_a_S, double radius_a, const fcl::CollisionGeometryd& b,
                        const Eigen::Isometry3d& X_SB, double cutoff, const Eigen::Vector3d& primary_direction,
                        double max_cos, PairDistanceResult* features, int max_features) noexcept {
  constexpr int kMaxDirections = 8;
  if (!isOBBRSSMesh(b) || max_features <= 0) return 0;
  SupportShape shape_a;
  makeSupportShape(a, X_SA, shape_a);
  std::array<Eigen::Vector3d, kMaxDirections> directions;
  directions[0] = primary_direction;
  FeatureFilter filter{directions.data(), 1, max_cos};
  int found = 0;
  while (found < max_features && filter.count < kMaxDirections) {
    const MeshDistanceResult d = meshDistance(
        shape_a, centre_a_S, radius_a, static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(b), X_SB, cutoff, &filter);
    if (d.triangle < 0 || d.overlapping || !(d.distance > 0.0) || d.distance > cutoff) break;
    PairDistanceResult& feature = features[found++];
    feature.distance = d.distance;
    feature.p_A_S = d.p_A_S;
    feature.p_B_S = d.p_B_S;
    feature.overlapping = false;
    feature.exact = d.exact;
    directions[static_cast<std::size_t>(filter.count++)] = (d.p_A_S - d.p_B_S) / d.distance;
  }
  return found;
}

}  // namespace cdik::core::distance
