#include "cdik/core/distance/mesh_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cdik/core/distance/gjk_distance.hpp"

namespace cdik::core::distance {
namespace {

using Vec = Eigen::Vector3d;

/// Depth of the walk's stack: FCL's builder splits at the mean, so a mesh of n triangles has a tree about
/// 2 log2(n) deep; 128 covers any mesh an obstacle file holds with room to spare.
constexpr int kStackDepth = 128;

struct Pending {
  int node;
  double lower_bound;
};

/// A certified lower bound of the distance from `shape` to the node's box: the bounding sphere first (cheap),
/// then GJK against the box when the sphere bound does not already exceed `enough`.
double nodeLowerBound(const SupportShape& shape, const Vec& centre_S, double radius, const fcl::OBBRSSd& bv,
                      const Eigen::Isometry3d& X_SM, double enough) {
  const Eigen::Matrix3d R_SB = X_SM.linear() * bv.obb.axis;
  const Vec p_SB = X_SM * bv.obb.To;
  const Vec local = R_SB.transpose() * (centre_S - p_SB);
  const Vec outside = (local.cwiseAbs() - bv.obb.extent).cwiseMax(0.0);
  const double sphere_bound = outside.norm() - radius;
  if (sphere_bound >= enough) return sphere_bound;
  const GjkResult box = gjkDistance(shape, boxShape(R_SB, p_SB, bv.obb.extent));
  return box.overlapping ? 0.0 : std::max(sphere_bound, box.lower_bound);
}

/// True when the triangle's nearest-point direction differs enough from every direction of the filter. An
/// overlapping triangle is always admitted (it has no direction, and it must not be missed).
bool admitted(const FeatureFilter& filter, const GjkResult& d) {
  if (d.overlapping || !(d.distance > 0.0)) return true;
  const Vec direction = (d.p_A_S - d.p_B_S) / d.distance;
  for (int i = 0; i < filter.count; ++i) {
    if (direction.dot(filter.directions[i]) >= filter.max_cos) return false;
  }
  return true;
}

}  // namespace

MeshDistanceResult meshDistance(const SupportShape& shape, const Vec& centre_S, double radius,
                                const fcl::BVHModel<fcl::OBBRSSd>& mesh, const Eigen::Isometry3d& X_SM, double cutoff,
                                const FeatureFilter* filter) noexcept {
  MeshDistanceResult result;
  double best = std::numeric_limits<double>::infinity();
  double unsearched = std::numeric_limits<double>::infinity();  // the least bound of subtrees left out
  double beyond = std::numeric_limits<double>::infinity();      // the least bound of subtrees past the cutoff
  if (mesh.getNumBVs() <= 0 || mesh.tri_indices == nullptr || mesh.vertices == nullptr) {
    result.distance = best;
    return result;
  }
  std::array<Pending, kStackDepth> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = {0, nodeLowerBound(shape, centre_S, radius, mesh.getBV(0).bv, X_SM, cutoff)};
  while (top > 0) {
    const Pending pending = stack[static_cast<std::size_t>(--top)];
    if (pending.lower_bound >= best) continue;
    if (pending.lower_bound > cutoff) {
      beyond = std::min(beyond, pending.lower_bound);
      continue;
    }
    ++result.nodes_visited;
    const fcl::BVNode<fcl::OBBRSSd>& node = mesh.getBV(pending.node);
    if (node.isLeaf()) {
      const int id = node.primitiveId();
      const fcl::Triangle& t = mesh.tri_indices[id];
      const GjkResult d = gjkDistance(
          shape, triangleShape(X_SM * mesh.vertices[t[0]], X_SM * mesh.vertices[t[1]], X_SM * mesh.vertices[t[2]]));
      if (filter != nullptr && !admitted(*filter, d)) continue;
      if (d.overlapping) {
        result.distance = 0.0;
        result.overlapping = true;
        result.triangle = id;
        return result;
      }
      if (d.distance < best) {
        best = d.distance;
        result.p_A_S = d.p_A_S;
        result.p_B_S = d.p_B_S;
        result.triangle = id;
      }
      continue;
    }
    const double limit = std::min(best, cutoff);
    const int left = node.leftChild();
    const int right = node.rightChild();
    const double left_bound = nodeLowerBound(shape, centre_S, radius, mesh.getBV(left).bv, X_SM, limit);
    const double right_bound = nodeLowerBound(shape, centre_S, radius, mesh.getBV(right).bv, X_SM, limit);
    // Pushed farther first, so that the nearer is searched first and tightens `best` for the other.
    const bool left_first = left_bound <= right_bound;
    const Pending order[2] = {{left_first ? right : left, left_first ? right_bound : left_bound},
                              {left_first ? left : right, left_first ? left_bound : right_bound}};
    for (const Pending& child : order) {
      if (child.lower_bound >= best) continue;
      if (top == kStackDepth) {
        unsearched = std::min(unsearched, child.lower_bound);
        result.exact = false;
        continue;
      }
      stack[static_cast<std::size_t>(top++)] = child;
    }
  }
  if (unsearched < best) {
    best = unsearched;  // a lower bound: safe, not exact
    result.triangle = -1;
  }
  if (beyond < best) {
    best = beyond;  // nothing within the cutoff: a lower bound above it
    result.triangle = -1;
  }
  result.distance = best;
  return result;
}

}  // namespace cdik::core::distance
