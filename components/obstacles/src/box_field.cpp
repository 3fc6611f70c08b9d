#include "cdik/obstacles/box_field.hpp"

#include "cdik/core/distance/gjk_distance.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/narrowphase/distance_result.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cdik::obstacles {
namespace {

constexpr int kLeafBoxes = 4;
constexpr int kMaxTreeDepth = 60;  // the traversal stack holds one pending node per level

/// Lower bound of the distance between `body` and the axis-aligned box (center, half) in M: each of the
/// bounds is the separation of two sets that contain the body and the box, so the largest is still a bound.
double lowerBound(const BodyInMap& body, const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  // Sphere: distance of its centre to the box, less the radius.
  const Eigen::Vector3d outside = ((body.sphere_center_M - center).cwiseAbs() - half).cwiseMax(0.0);
  double bound = outside.norm() - body.sphere_radius;
  // The body's own axis-aligned box: the exact distance of two boxes.
  const Eigen::Vector3d gap =
      (body.aabb_min_M - (center + half)).cwiseMax((center - half) - body.aabb_max_M).cwiseMax(0.0);
  bound = std::max(bound, gap.norm());
  if (body.obb_valid) {
    // Separation along the oriented box's three axes.
    const Eigen::Vector3d d = center - body.obb_center_M;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = body.obb_axes_M.col(k);
      const double separation = std::abs(d.dot(axis)) - body.obb_half[k] - half.dot(axis.cwiseAbs());
      bound = std::max(bound, separation);
    }
  }
  return bound;
}

/// Distance of a body that overlaps the box (or touches it within GJK's tolerance): the face of least
/// overlap of the box against the body's extent in M. Points and normal in M.
core::ObstacleHit overlapHit(const BodyInMap& body, const MapBox& box) {
  const Eigen::Vector3d box_min = box.center_M - box.half_M;
  const Eigen::Vector3d box_max = box.center_M + box.half_M;
  int best_axis = 0;
  double best_sign = 1.0;
  double best_depth = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double push_plus = box_max[i] - body.aabb_min_M[i];  // move the body towards +i by this much
    const double push_minus = body.aabb_max_M[i] - box_min[i];
    if (push_plus < best_depth) {
      best_depth = push_plus;
      best_axis = i;
      best_sign = 1.0;
    }
    if (push_minus < best_depth) {
      best_depth = push_minus;
      best_axis = i;
      best_sign = -1.0;
    }
  }
  core::ObstacleHit hit;
  hit.normal_S = Eigen::Vector3d::Zero();
  hit.normal_S[best_axis] = best_sign;
  // The body-side point: the body's extreme along -normal, centred on the overlap of the two on the other axes
  // (a point that does not jump between hull vertices from one cycle to the next).
  for (int i = 0; i < 3; ++i) {
    if (i == best_axis) {
      hit.p_SoA_S[i] = best_sign > 0.0 ? body.aabb_min_M[i] : body.aabb_max_M[i];
    } else {
      const double low = std::max(body.aabb_min_M[i], box_min[i]);
      const double high = std::min(body.aabb_max_M[i], box_max[i]);
      hit.p_SoA_S[i] = 0.5 * (low + high);
    }
  }
  hit.distance = -best_depth;
  hit.p_SoB_S = hit.p_SoA_S + best_depth * hit.normal_S;
  return hit;
}

}  // namespace

HitSet::HitSet(core::ObstacleHit* storage, int capacity, const HitSelection& selection)
    : hits_(storage),
      capacity_(std::max(0, capacity)),
      same_normal_cos_(std::cos(selection.same_normal_angle)),
      same_point_distance_sq_(selection.same_point_distance * selection.same_point_distance) {}

void HitSet::offer(const core::ObstacleHit& hit) {
  if (capacity_ == 0) return;
  for (int k = 0; k < count_; ++k) {
    core::ObstacleHit& kept = hits_[k];
    if (kept.normal_S.dot(hit.normal_S) >= same_normal_cos_ &&
        (kept.p_SoA_S - hit.p_SoA_S).squaredNorm() <= same_point_distance_sq_) {
      if (hit.distance < kept.distance) kept = hit;
      return;
    }
  }
  if (count_ < capacity_) {
    hits_[count_++] = hit;
    return;
  }
  int farthest = 0;
  for (int k = 1; k < count_; ++k) {
    if (hits_[k].distance > hits_[farthest].distance) farthest = k;
  }
  if (hit.distance < hits_[farthest].distance) hits_[farthest] = hit;
}

double HitSet::farthest() const {
  double farthest = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < count_; ++k) farthest = std::max(farthest, hits_[k].distance);
  return farthest;
}

BodyInMap BodyInMap::make(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                          const Eigen::Vector3d& p_SoCenter_S, double radius, const Eigen::Isometry3d& X_MS) noexcept {
  BodyInMap body;
  body.geometry = &geometry;
  body.X_MG = X_MS * X_SG;
  body.exact_gjk = core::distance::makeSupportShape(geometry, body.X_MG, body.shape_M);
  body.sphere_center_M = X_MS * p_SoCenter_S;
  body.sphere_radius = radius;
  const Eigen::Matrix3d R_MG = body.X_MG.linear();
  body.obb_axes_M = R_MG;
  // The geometry's local box: from the primitive's dimensions, or FCL's local AABB when it was computed.
  Eigen::Vector3d local_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d local_half = Eigen::Vector3d::Zero();
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX:
      local_half = 0.5 * static_cast<const fcl::Boxd&>(geometry).side;
      body.obb_valid = true;
      break;
    case fcl::GEOM_SPHERE: {
      const double r = static_cast<const fcl::Sphered&>(geometry).radius;
      local_half = Eigen::Vector3d::Constant(r);
      body.obb_valid = true;
      break;
    }
    case fcl::GEOM_CYLINDER: {
      const auto& cylinder = static_cast<const fcl::Cylinderd&>(geometry);
      local_half = Eigen::Vector3d(cylinder.radius, cylinder.radius, 0.5 * cylinder.lz);
      body.obb_valid = true;
      break;
    }
    default: {
      const fcl::AABBd& aabb = geometry.aabb_local;
      if ((aabb.min_.array() <= aabb.max_.array()).all()) {
        local_center = aabb.center();
        local_half = 0.5 * (aabb.max_ - aabb.min_);
        body.obb_valid = true;
      }
    }
  }
  body.obb_center_M = body.X_MG * local_center;
  body.obb_half = local_half;
  if (geometry.getNodeType() == fcl::GEOM_CONVEX) {
    // The exact bounds of the hull in M: a vertex scan (tens of vertices).
    body.aabb_min_M = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    body.aabb_max_M = -body.aabb_min_M;
    for (const Eigen::Vector3d& v_G : static_cast<const fcl::Convexd&>(geometry).getVertices()) {
      const Eigen::Vector3d v_M = body.X_MG * v_G;
      body.aabb_min_M = body.aabb_min_M.cwiseMin(v_M);
      body.aabb_max_M = body.aabb_max_M.cwiseMax(v_M);
    }
  } else if (body.obb_valid) {
    const Eigen::Vector3d extent = R_MG.cwiseAbs() * local_half;
    body.aabb_min_M = body.obb_center_M - extent;
    body.aabb_max_M = body.obb_center_M + extent;
  } else {
    body.aabb_min_M = body.sphere_center_M - Eigen::Vector3d::Constant(radius);
    body.aabb_max_M = body.sphere_center_M + Eigen::Vector3d::Constant(radius);
  }
  return body;
}

BoxField::BoxField(std::vector<MapBox> boxes_M, const Eigen::Isometry3d& X_SM, double resolution)
    : boxes_(std::move(boxes_M)),
      X_SM_(X_SM),
      X_MS_(X_SM.inverse()),
      resolution_(resolution),
      request_(true, false, 0.0, 0.0, 1e-9, fcl::GST_INDEP) {
  if (boxes_.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 2)) {
    throw std::invalid_argument("too many boxes for one map");
  }
  if (!boxes_.empty()) {
    nodes_.reserve(2 * boxes_.size() / kLeafBoxes + 2);
    build(0, static_cast<int>(boxes_.size()), 0);
  }
}

int BoxField::build(int begin, int end, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = -min;
  Eigen::Vector3d center_min = min;
  Eigen::Vector3d center_max = max;
  for (int i = begin; i < end; ++i) {
    const MapBox& box = boxes_[static_cast<std::size_t>(i)];
    min = min.cwiseMin(box.center_M - box.half_M);
    max = max.cwiseMax(box.center_M + box.half_M);
    center_min = center_min.cwiseMin(box.center_M);
    center_max = center_max.cwiseMax(box.center_M);
  }
  nodes_[static_cast<std::size_t>(index)].min_M = min;
  nodes_[static_cast<std::size_t>(index)].max_M = max;
  if (end - begin <= kLeafBoxes || depth >= kMaxTreeDepth) {
    nodes_[static_cast<std::size_t>(index)].first = begin;
    nodes_[static_cast<std::size_t>(index)].count = end - begin;
    return index;
  }
  // Median split along the axis where the box centres spread most.
  int axis = 0;
  (center_max - center_min).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(boxes_.begin() + begin, boxes_.begin() + middle, boxes_.begin() + end,
                   [axis](const MapBox& a, const MapBox& b) { return a.center_M[axis] < b.center_M[axis]; });
  build(begin, middle, depth + 1);  // the left child is index + 1
  const int right = build(middle, end, depth + 1);
  nodes_[static_cast<std::size_t>(index)].first = right;
  nodes_[static_cast<std::size_t>(index)].count = 0;
  return index;
}

void BoxField::query(const BodyInMap& body, double max_distance, HitSet& hits, double& nearest) const noexcept {
  if (nodes_.empty()) return;
  struct Candidate {
    double bound;
    std::int32_t box;
  };
  std::array<Candidate, kMaxCandidates> candidates;
  int candidate_count = 0;
  std::array<std::int32_t, kMaxTreeDepth + 2> stack;
  int top = 0;
  stack[static_cast<std::size_t>(top++)] = 0;
  double pruned_bound = std::numeric_limits<double>::infinity();
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[static_cast<std::size_t>(--top)])];
    const Eigen::Vector3d center = 0.5 * (node.min_M + node.max_M);
    const Eigen::Vector3d half = 0.5 * (node.max_M - node.min_M);
    const double node_bound = lowerBound(body, center, half);
    if (node_bound > max_distance) {
      pruned_bound = std::min(pruned_bound, node_bound);
      continue;
    }
    if (node.count == 0) {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[static_cast<std::size_t>(top++)] = node.first;
      stack[static_cast<std::size_t>(top++)] = self + 1;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const MapBox& box = boxes_[static_cast<std::size_t>(i)];
      const double bound = lowerBound(body, box.center_M, box.half_M);
      if (bound > max_distance) {
        pruned_bound = std::min(pruned_bound, bound);
        continue;
      }
      if (candidate_count < kMaxCandidates) {
        candidates[static_cast<std::size_t>(candidate_count++)] = {bound, i};
        continue;
      }
      // Full (a body inside a dense cloud of voxels): keep the candidates with the smallest bounds.
      auto worst = std::max_element(candidates.begin(), candidates.end(),
                                    [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; });
      // The one dropped still bounds the nearest distance from below.
      pruned_bound = std::min(pruned_bound, std::max(bound, worst->bound));
      if (bound < worst->bound) *worst = {bound, i};
    }
  }
  nearest = std::min(nearest, pruned_bound);
  std::sort(candidates.begin(), candidates.begin() + candidate_count,
            [](const Candidate& a, const Candidate& b) { return a.bound < b.bound; });
  const Eigen::Matrix3d& R_SM = X_SM_.linear();
  const Eigen::Vector3d& p_SM = X_SM_.translation();
  fcl::DistanceResultd result;
  for (int c = 0; c < candidate_count; ++c) {
    const Candidate& candidate = candidates[static_cast<std::size_t>(c)];
    if (hits.full() && candidate.bound > hits.farthest()) break;
    const MapBox& box = boxes_[static_cast<std::size_t>(candidate.box)];
    double distance = 0.0;
    Eigen::Vector3d p_A;
    Eigen::Vector3d p_B;
    if (body.exact_gjk) {
      const core::distance::GjkResult exact = core::distance::gjkDistance(
          body.shape_M, core::distance::boxShape(Eigen::Matrix3d::Identity(), box.center_M, box.half_M));
      distance = exact.distance;
      p_A = exact.p_A_S;
      p_B = exact.p_B_S;
    } else {
      // Other shapes: FCL's GJK (its distances can be too large for convex shapes, see core/distance/gjk_distance.hpp).
      const fcl::Boxd shape(2.0 * box.half_M);
      fcl::Transform3d X_MB = fcl::Transform3d::Identity();
      X_MB.translation() = box.center_M;
      result.clear();
      fcl::distance(&shape, X_MB, body.geometry, body.X_MG, request_, result);
      distance = result.min_distance;
      p_A = result.nearest_points[1];
      p_B = result.nearest_points[0];
    }
    core::ObstacleHit hit;
    const double separation = (p_A - p_B).norm();
    if (distance > 0.0 && separation > 1e-12) {
      hit.distance = distance;
      hit.p_SoA_S = p_A;
      hit.p_SoB_S = p_B;
      hit.normal_S = (p_A - p_B) / separation;
    } else {
      hit = overlapHit(body, box);
    }
    nearest = std::min(nearest, hit.distance);
    if (hit.distance > max_distance) continue;
    // M -> S.
    hit.p_SoA_S = R_SM * hit.p_SoA_S + p_SM;
    hit.p_SoB_S = R_SM * hit.p_SoB_S + p_SM;
    hit.normal_S = R_SM * hit.normal_S;
    hits.offer(hit);
  }
}

}  // namespace cdik::obstacles
