#include "cdik/core/distance/pair_distance.hpp"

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

}  // namespace cdik::core::distance
