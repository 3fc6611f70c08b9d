#include "cdik/reference/scene_distance.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cdik::reference {
namespace {

Polytope transformed(const Polytope& P, const Eigen::Isometry3d& X) {
  Polytope out = P;
  for (Eigen::Vector3d& v : out.vertices) v = X * v;
  return out;
}

Answer swapped(Answer answer) {
  std::swap(answer.p_A, answer.p_B);
  return answer;
}

}  // namespace

ReferenceShape referenceShape(const fcl::CollisionGeometryd& geometry) {
  ReferenceShape shape;
  switch (geometry.getNodeType()) {
    case fcl::GEOM_CONVEX:
      shape.kind = ReferenceShape::Kind::kPolytope;
      shape.polytope = placed(static_cast<const fcl::Convexd&>(geometry), Eigen::Isometry3d::Identity());
      break;
    case fcl::GEOM_BOX:
      shape.kind = ReferenceShape::Kind::kPolytope;
      shape.polytope = boxPolytope(Eigen::Isometry3d::Identity(), 0.5 * static_cast<const fcl::Boxd&>(geometry).side);
      break;
    case fcl::GEOM_SPHERE:
      shape.kind = ReferenceShape::Kind::kSphere;
      shape.radius = static_cast<const fcl::Sphered&>(geometry).radius;
      break;
    case fcl::GEOM_CYLINDER:
      shape.kind = ReferenceShape::Kind::kCylinder;
      shape.radius = static_cast<const fcl::Cylinderd&>(geometry).radius;
      shape.half_length = 0.5 * static_cast<const fcl::Cylinderd&>(geometry).lz;
      break;
    case fcl::BV_OBBRSS: {
      const auto& mesh = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(geometry);
      shape.kind = ReferenceShape::Kind::kMesh;
      shape.polytope.vertices.assign(mesh.vertices, mesh.vertices + mesh.num_vertices);
      for (int t = 0; t < mesh.num_tris; ++t) {
        const fcl::Triangle& triangle = mesh.tri_indices[t];
        shape.polytope.triangles.push_back(
            {static_cast<int>(triangle[0]), static_cast<int>(triangle[1]), static_cast<int>(triangle[2])});
      }
      break;
    }
    default:
      break;
  }
  return shape;
}

Answer shapeDistance(const ReferenceShape& a, const Eigen::Isometry3d& X_SA, const ReferenceShape& b,
                     const Eigen::Isometry3d& X_SB, bool& covered) {
  using Kind = ReferenceShape::Kind;
  covered = true;
  auto cylinder = [](const ReferenceShape& s, const Eigen::Isometry3d& X) {
    return Cylinder{X.linear(), X.translation(), s.radius, s.half_length};
  };
  if (a.kind == Kind::kPolytope) {
    const Polytope A = transformed(a.polytope, X_SA);
    switch (b.kind) {
      case Kind::kPolytope:
        return distance(A, transformed(b.polytope, X_SB));
      case Kind::kSphere:
        return distance(A, Sphere{X_SB.translation(), b.radius});
      case Kind::kCylinder:
        return distance(A, cylinder(b, X_SB));
      case Kind::kMesh:
        return meshDistance(A, transformed(b.polytope, X_SB));
      default:
        break;
    }
  } else if (b.kind == Kind::kPolytope && a.kind != Kind::kUnsupported) {
    return swapped(shapeDistance(b, X_SB, a, X_SA, covered));
  } else if (a.kind == Kind::kSphere && b.kind == Kind::kSphere) {
    Answer answer;
    const Eigen::Vector3d between = X_SB.translation() - X_SA.translation();
    const double centres = between.norm();
    if (centres > a.radius + b.radius) {
      const Eigen::Vector3d n = between / centres;
      answer.p_A = X_SA.translation() + a.radius * n;
      answer.p_B = X_SB.translation() - b.radius * n;
      answer.distance = answer.lower_bound = centres - a.radius - b.radius;
      answer.certified = true;
    }
    return answer;
  }
  covered = false;
  return Answer{};
}

SceneReference::SceneReference(const core::SceneModel& model) {
  for (const core::CollisionBody& body : model.robot_bodies) {
    robot_shapes_.push_back(body.geometry ? referenceShape(*body.geometry) : ReferenceShape{});
  }
  for (const core::CollisionBody& body : model.obstacles) {
    obstacle_shapes_.push_back(body.geometry ? referenceShape(*body.geometry) : ReferenceShape{});
  }
}

SceneDistance SceneReference::measure(const core::SceneModel& model, const core::Workspace& placed,
                                      unsigned figures) const {
  SceneDistance result;
  const bool per_obstacle = (figures & SceneDistance::kPerObstacle) != 0;
  const bool between_chains = (figures & SceneDistance::kBetweenChains) != 0;
  if (per_obstacle) result.min_obstacle_distance.assign(model.obstacles.size(), SceneDistance::kFar);
  struct Candidate {
    std::size_t pair;
    double bound;
  };
  std::vector<Candidate> candidates;
  for (std::size_t p = 0; p < model.pairs.size(); ++p) {
    const core::CollisionPair& pair = model.pairs[p];
    const auto a = static_cast<std::size_t>(pair.body_a);
    const auto b = static_cast<std::size_t>(pair.body_b);
    const bool self = pair.kind == core::PairKind::kSelf;
    const core::CollisionBody& body_a = model.robot_bodies[a];
    const core::CollisionBody& body_b = self ? model.robot_bodies[b] : model.obstacles[b];
    if (!body_a.geometry || !body_b.geometry) continue;
    if (placed.robot_bodies[a].geometry != body_a.geometry ||
        (self && placed.robot_bodies[b].geometry != body_b.geometry)) {
      ++result.uncovered_pairs;  // an attachment the reference was not built with
      continue;
    }
    if (self && body_a.chain == body_b.chain && std::abs(body_a.link - body_b.link) <= 1) continue;
    const Eigen::Vector3d centre_a = placed.X_S_robot_geometry[a] * body_a.p_GoCenter_G;
    const Eigen::Vector3d centre_b = self ? Eigen::Vector3d(placed.X_S_robot_geometry[b] * body_b.p_GoCenter_G)
                                          : Eigen::Vector3d(placed.X_S_obstacle_geometry[b] * body_b.p_GoCenter_G);
    candidates.push_back({p, (centre_a - centre_b).norm() - body_a.bounding_radius - body_b.bounding_radius});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.bound < y.bound; });
  for (const Candidate& candidate : candidates) {
    const core::CollisionPair& pair = model.pairs[candidate.pair];
    const auto a = static_cast<std::size_t>(pair.body_a);
    const auto b = static_cast<std::size_t>(pair.body_b);
    const bool self = pair.kind == core::PairKind::kSelf;
    const auto chain_a = static_cast<std::size_t>(model.robot_bodies[a].chain);
    const std::size_t chain_b = self ? static_cast<std::size_t>(model.robot_bodies[b].chain) : chain_a;
    auto& best_a = self ? result.min_self_distance[chain_a] : result.min_distance[chain_a];
    auto& best_b = self ? result.min_self_distance[chain_b] : result.min_distance[chain_a];
    // The figure of the pair's kind beside the chains', when asked for: between chains, or to this obstacle.
    // Each starts far, so it stops the pruning for its pairs: asked for only where needed.
    double unused = 0.0;
    double* kind = &unused;
    if (self && chain_a != chain_b && between_chains) kind = &result.min_chain_distance;
    if (!self && per_obstacle) kind = &result.min_obstacle_distance[b];
    double& best_kind = *kind;
    if (candidate.bound >= std::max({best_a, best_b, best_kind})) continue;  // cannot improve any figure
    bool covered = false;
    const Answer answer = self ? shapeDistance(robot_shapes_[a], placed.X_S_robot_geometry[a], robot_shapes_[b],
                                               placed.X_S_robot_geometry[b], covered)
                               : shapeDistance(robot_shapes_[a], placed.X_S_robot_geometry[a], obstacle_shapes_[b],
                                               placed.X_S_obstacle_geometry[b], covered);
    if (!covered) {
      ++result.uncovered_pairs;
      continue;
    }
    double d = answer.lower_bound;  // the certified side of the reference's interval
    if (!answer.certified) {
      ++result.overlapping_pairs;
      d = 0.0;
    }
    if (!self && d < best_a) result.closest_pair = static_cast<int>(candidate.pair);
    best_a = std::min(best_a, d);
    best_b = std::min(best_b, d);
    if (kind != &unused) best_kind = std::min(best_kind, d);
  }
  return result;
}

}  // namespace cdik::reference
