#include "support/distance_cases.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/distance/pair_distance.hpp"
#include "cdik/core/fcl_shapes.hpp"
#include "cdik/core/mesh_io.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core::testing {
namespace {

using Vec = Eigen::Vector3d;
enum class Placement { kRandom, kParallel, kAxisAligned };

const char* placementName(Placement placement) {
  switch (placement) {
    case Placement::kRandom:
      return "random";
    case Placement::kParallel:
      return "nearly parallel faces";
    default:
      return "axis-aligned faces";
  }
}

Eigen::Matrix3d randomRotation(std::mt19937_64& random) {
  std::normal_distribution<double> gaussian;
  return Eigen::Quaterniond(gaussian(random), gaussian(random), gaussian(random), gaussian(random))
      .normalized()
      .toRotationMatrix();
}

Vec randomUnit(std::mt19937_64& random) {
  std::normal_distribution<double> gaussian;
  Vec u(gaussian(random), gaussian(random), gaussian(random));
  return u.norm() > 1e-12 ? Vec(u.normalized()) : Vec::UnitX();
}

double uniform(std::mt19937_64& random, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(random);
}

double logUniform(std::mt19937_64& random, double lo, double hi) {
  return std::exp(uniform(random, std::log(lo), std::log(hi)));
}

void boundingSphereOf(const std::vector<Vec>& points, Vec& centre, double& radius) {
  centre.setZero();
  for (const Vec& p : points) centre += p;
  centre /= static_cast<double>(points.size());
  radius = 0.0;
  for (const Vec& p : points) radius = std::max(radius, (p - centre).norm());
}

/// An L-shaped block (a concave corner along z), 0.4 x 0.4 x 0.3 m, arms 0.1 m thick.
TriangleMesh lBlock() {
  const std::vector<std::array<double, 2>> outline = {{0, 0}, {0.4, 0}, {0.4, 0.1}, {0.1, 0.1}, {0.1, 0.4}, {0, 0.4}};
  TriangleMesh mesh;
  for (const double z : {0.0, 0.3}) {
    for (const auto& [x, y] : outline) mesh.vertices.emplace_back(x, y, z);
  }
  // Caps: the L as two quads (0,1,2,3) and (0,3,4,5), two triangles each.
  for (const int base : {0, 6}) {
    for (const std::array<int, 3>& t : std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}}) {
      mesh.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    mesh.triangles.push_back({i, j, 6 + j});
    mesh.triangles.push_back({i, 6 + j, 6 + i});
  }
  return mesh;
}

std::string describe(const fcl::CollisionGeometryd& geometry) {
  std::ostringstream out;
  out.precision(17);
  switch (geometry.getNodeType()) {
    case fcl::GEOM_BOX:
      out << "box " << static_cast<const fcl::Boxd&>(geometry).side.transpose();
      break;
    case fcl::GEOM_SPHERE:
      out << "sphere " << static_cast<const fcl::Sphered&>(geometry).radius;
      break;
    case fcl::GEOM_CYLINDER:
      out << "cylinder r " << static_cast<const fcl::Cylinderd&>(geometry).radius << " lz "
          << static_cast<const fcl::Cylinderd&>(geometry).lz;
      break;
    default:
      out << "node type " << geometry.getNodeType();
  }
  return out.str();
}

}  // namespace

const char* distancePairKindName(DistancePairKind kind) {
  switch (kind) {
    case DistancePairKind::kHullHull:
      return "hull-hull";
    case DistancePairKind::kHullBox:
      return "hull-box";
    case DistancePairKind::kHullSphere:
      return "hull-sphere";
    case DistancePairKind::kHullCylinder:
      return "hull-cylinder";
    default:
      return "hull-mesh";
  }
}

void DistanceCaseStats::add(const DistanceCaseStats& other) {
  pairs += other.pairs;
  separated += other.separated;
  overlapping_agreed += other.overlapping_agreed;
  uncertified_disputed += other.uncertified_disputed;
  max_overestimate = std::max(max_overestimate, other.max_overestimate);
  if (other.max_error > max_error) worst = other.worst;
  max_error = std::max(max_error, other.max_error);
}

DistanceCases::DistanceCases(unsigned seed, const std::string& shared_dir) : random_(seed) {
  auto addHull = [&](const std::shared_ptr<fcl::Convexd>& hull, bool is_box, const Vec& half) {
    Vec centre;
    double radius = 0.0;
    boundingSphereOf(hull->getVertices(), centre, radius);
    hulls_.push_back(hull);
    hull_radius_.push_back(centre.norm() + radius);  // about G's origin, where the placements put it
    hull_is_box_.push_back(is_box);
    hull_half_.push_back(half);
  };
  // The embedded UR10e's link hulls.
  const LoadedScene loaded = loadScene("ur10e_box");
  for (const CollisionBody& body : loaded.model.robot_bodies) {
    if (body.geometry && body.geometry->getNodeType() == fcl::GEOM_CONVEX) {
      auto hull = std::make_shared<fcl::Convexd>(static_cast<const fcl::Convexd&>(*body.geometry));
      addHull(hull, false, Vec::Zero());
    }
  }
  // Random hulls of 6-60 points in ellipsoids.
  for (int h = 0; h < 12; ++h) {
    const Vec axes(uniform(random_, 0.01, 0.3), uniform(random_, 0.01, 0.3), uniform(random_, 0.01, 0.3));
    std::vector<Vec> points;
    const int count = static_cast<int>(uniform(random_, 6, 60));
    for (int k = 0; k < count; ++k) points.push_back(randomUnit(random_).cwiseProduct(axes) * uniform(random_, 0.5, 1));
    addHull(makeFclConvex(computeConvexHull(points)), false, Vec::Zero());
  }
  // Box-shaped hulls: axis-aligned faces in their own frame.
  for (int h = 0; h < 4; ++h) {
    const Vec half(uniform(random_, 0.01, 0.2), uniform(random_, 0.01, 0.2), uniform(random_, 0.01, 0.2));
    std::vector<Vec> corners;
    for (int i = 0; i < 8; ++i) {
      corners.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                           (i & 4) ? half.z() : -half.z());
    }
    addHull(makeFclConvex(computeConvexHull(corners)), true, half);
  }
  auto makeMesh = [](const TriangleMesh& mesh) {
    Mesh out;
    out.model = makeFclMesh(mesh);
    out.triangles.vertices = mesh.vertices;
    out.triangles.triangles = mesh.triangles;
    Vec centre;
    boundingSphereOf(mesh.vertices, centre, out.radius);
    return out;
  };
  l_block_ = makeMesh(lBlock());
  const std::filesystem::path real =
      std::filesystem::path(shared_dir) / "data/ur_description/meshes/ur10e/collision/upperarm.stl";
  if (!shared_dir.empty() && std::filesystem::exists(real)) {
    real_mesh_ = std::make_unique<Mesh>(makeMesh(loadTriangleMesh(real.string())));
  }
}

void DistanceCases::run(DistancePairKind kind, long count, DistanceCaseStats& stats) {
  for (long n = 0; n < count; ++n) {
    const auto hull_index = static_cast<std::size_t>(random_() % hulls_.size());
    const fcl::Convexd& hull = *hulls_[hull_index];
    const double radius_a = hull_radius_[hull_index];
    const bool box_hull = hull_is_box_[hull_index];
    const bool flat_pair = kind == DistancePairKind::kHullBox || kind == DistancePairKind::kHullHull;
    Placement placement = static_cast<Placement>(random_() % 3);
    if (placement == Placement::kParallel && !flat_pair) placement = Placement::kRandom;
    Eigen::Isometry3d X_SA = Eigen::Isometry3d::Identity();
    if (placement != Placement::kAxisAligned) X_SA.linear() = randomRotation(random_);
    // b's placement: near a, by its size.
    Eigen::Isometry3d X_SB = Eigen::Isometry3d::Identity();
    auto placeNear = [&](double radius_b) {
      if (placement != Placement::kAxisAligned) X_SB.linear() = randomRotation(random_);
      X_SB.translation() = randomUnit(random_) * (radius_a + radius_b) * uniform(random_, 0.2, 1.3);
    };
    // Face to face: b's box (half_b) beyond a's face k by `gap`, slid along the face, turned by a small angle.
    auto placeFaceToFace = [&](const Vec& half_a, const Vec& half_b) {
      const int k = static_cast<int>(random_() % 3);
      const double side = (random_() % 2) ? 1.0 : -1.0;
      const double gap = logUniform(random_, 1e-6, 1e-2);
      Vec offset = Vec::Zero();
      for (int i = 0; i < 3; ++i) offset[i] = uniform(random_, -1, 1) * (half_a[i] + half_b[i]);
      offset[k] = side * (half_a[k] + half_b[k] + gap);
      Eigen::Matrix3d turn = Eigen::Matrix3d::Identity();
      if (placement == Placement::kParallel) {
        turn = Eigen::AngleAxisd(logUniform(random_, 1e-8, 1e-2), randomUnit(random_)).toRotationMatrix();
      }
      X_SB.linear() = X_SA.linear() * turn;
      X_SB.translation() = X_SA * offset;
    };
    const cdik::reference::Polytope A = cdik::reference::placed(hull, X_SA);
    cdik::reference::Answer expected;
    std::shared_ptr<fcl::CollisionGeometryd> b;
    const Mesh* mesh = nullptr;
    switch (kind) {
      case DistancePairKind::kHullHull: {
        const auto other = static_cast<std::size_t>(random_() % hulls_.size());
        if (placement != Placement::kRandom && box_hull && hull_is_box_[other]) {
          placeFaceToFace(hull_half_[hull_index], hull_half_[other]);
        } else {
          placeNear(hull_radius_[other]);
        }
        b = hulls_[other];
        expected = cdik::reference::distance(A, cdik::reference::placed(*hulls_[other], X_SB));
        break;
      }
      case DistancePairKind::kHullBox: {
        const Vec half(logUniform(random_, 0.005, 0.3), logUniform(random_, 0.005, 0.3),
                       logUniform(random_, 0.005, 0.3));
        if (placement != Placement::kRandom && box_hull) {
          placeFaceToFace(hull_half_[hull_index], half);
        } else {
          placeNear(half.norm());
        }
        b = std::make_shared<fcl::Boxd>(2.0 * half);
        expected = cdik::reference::distance(A, cdik::reference::boxPolytope(X_SB, half));
        break;
      }
      case DistancePairKind::kHullSphere: {
        const double r = logUniform(random_, 0.002, 0.2);
        placeNear(r);
        b = std::make_shared<fcl::Sphered>(r);
        expected = cdik::reference::distance(A, cdik::reference::Sphere{X_SB.translation(), r});
        break;
      }
      case DistancePairKind::kHullCylinder: {
        const double r = logUniform(random_, 0.005, 0.2);
        const double half_length = logUniform(random_, 0.005, 0.3);
        placeNear(std::hypot(r, half_length));
        b = std::make_shared<fcl::Cylinderd>(r, 2.0 * half_length);
        expected =
            cdik::reference::distance(A, cdik::reference::Cylinder{X_SB.linear(), X_SB.translation(), r, half_length});
        break;
      }
      case DistancePairKind::kHullMesh: {
        mesh = (real_mesh_ && random_() % 2) ? real_mesh_.get() : &l_block_;
        // a near a random point of the mesh's surface (in the L-block's corner a third of the time).
        const auto& tri = mesh->triangles.triangles[random_() % mesh->triangles.triangles.size()];
        double u = uniform(random_, 0, 1), v = uniform(random_, 0, 1);
        if (u + v > 1) u = 1 - u, v = 1 - v;
        Vec p_M = mesh->triangles.vertices[static_cast<std::size_t>(tri[0])] +
                  u * (mesh->triangles.vertices[static_cast<std::size_t>(tri[1])] -
                       mesh->triangles.vertices[static_cast<std::size_t>(tri[0])]) +
                  v * (mesh->triangles.vertices[static_cast<std::size_t>(tri[2])] -
                       mesh->triangles.vertices[static_cast<std::size_t>(tri[0])]);
        if (mesh == &l_block_ && random_() % 3 == 0) p_M = Vec(0.1, 0.1, uniform(random_, 0, 0.3));
        if (placement != Placement::kAxisAligned) X_SB.linear() = randomRotation(random_);
        X_SB.translation() =
            X_SA.translation() + randomUnit(random_) * radius_a * uniform(random_, 0.3, 1.6) - X_SB.linear() * p_M;
        b = mesh->model;
        cdik::reference::Polytope placed_mesh = mesh->triangles;
        for (Vec& vertex : placed_mesh.vertices) vertex = X_SB * vertex;
        expected = cdik::reference::meshDistance(A, placed_mesh);
        break;
      }
    }
    Vec centre_G;
    double sphere_radius = 0.0;
    boundingSphereOf(hull.getVertices(), centre_G, sphere_radius);
    const distance::PairDistanceResult got = distance::pairDistance(hull, X_SA, X_SA * centre_G, sphere_radius, *b,
                                                                    X_SB, std::numeric_limits<double>::infinity());
    ++stats.pairs;
    double error = 0.0;
    if (expected.certified) {
      ++stats.separated;
      const double measured = got.overlapping ? 0.0 : got.distance;
      stats.max_overestimate = std::max(stats.max_overestimate, measured - expected.distance);
      error = std::abs(measured - expected.distance);
    } else if (got.overlapping || got.distance <= 1e-6) {
      ++stats.overlapping_agreed;
    } else {
      ++stats.uncertified_disputed;
      error = got.distance;
    }
    if (error > stats.max_error) {
      std::ostringstream out;
      out.precision(17);
      out << distancePairKindName(kind) << ", " << placementName(placement) << ", hull " << hull_index << ": kernel ";
      if (got.overlapping) {
        out << "overlapping";
      } else {
        out << got.distance << " m";
      }
      out << ", reference ";
      if (expected.certified) {
        out << expected.distance << " m";
      } else {
        out << "uncertified (overlap, or its interval [" << expected.lower_bound << ", " << expected.distance
            << "] m too wide)";
      }
      // The pair itself, to reproduce it: b's kind-specific size is in `b`.
      const Eigen::Quaterniond R_a(X_SA.linear()), R_b(X_SB.linear());
      out << "; X_SA p " << X_SA.translation().transpose() << " q " << R_a.coeffs().transpose() << ", X_SB p "
          << X_SB.translation().transpose() << " q " << R_b.coeffs().transpose() << ", b " << describe(*b);
      stats.worst = out.str();
      stats.max_error = error;
    }
  }
}

}  // namespace cdik::core::testing
