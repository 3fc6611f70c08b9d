// makeFclConvex and makeFclMesh: FCL's support function (the edge walk used for Convex with more than 32
// vertices) against brute force on real hulls, rejection of invalid hulls, and distances of FCL pairs against
// analytic values with both GJK implementations.

#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/embedded_description.hpp"
#include "cdik/core/fcl_shapes.hpp"
#include "cdik/core/mesh_io.hpp"

namespace cdik::core {
namespace {

std::string urDescriptionDir() {
  const char* from_environment = std::getenv("CDIK_SHARED_DIR");
  const std::string shared = from_environment != nullptr ? from_environment : CDIK_SHARED_DIR;
  const std::string dir = shared + "/data/ur_description";
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

constexpr double kPi = 3.14159265358979323846;

// Points on a sphere of `radius` about the origin, including the six axis poles (so that the hull's extent
// along each axis is exactly the radius).
std::vector<Eigen::Vector3d> sampledSphere(double radius, int rings, int segments) {
  std::vector<Eigen::Vector3d> points = {radius * Eigen::Vector3d::UnitZ(), -radius * Eigen::Vector3d::UnitZ()};
  for (int i = 1; i < rings; ++i) {
    const double polar = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double azimuth = 2.0 * kPi * j / segments;
      points.push_back(radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                std::sin(polar) * std::sin(azimuth), std::cos(polar)));
    }
  }
  return points;
}

// Corners of a box of `size` about the origin plus random points on its faces (not hull vertices).
std::vector<Eigen::Vector3d> sampledBox(const Eigen::Vector3d& size, unsigned seed) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d half = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    points.emplace_back((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(), (i & 4) ? half.z() : -half.z());
  }
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    Eigen::Vector3d p(unit(random), unit(random), unit(random));
    p[i % 3] = (i % 2) ? 1.0 : -1.0;
    points.push_back(p.cwiseProduct(half));
  }
  return points;
}

std::vector<Eigen::Vector3d> randomDirections(int count, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> directions;
  for (int i = 0; i < count; ++i) directions.emplace_back(normal(random), normal(random), normal(random));
  // The axes and diagonals too: ties between coplanar vertices are the hard case for an edge walk.
  for (int axis = 0; axis < 3; ++axis) {
    directions.push_back(Eigen::Vector3d::Unit(axis));
    directions.push_back(-Eigen::Vector3d::Unit(axis));
  }
  directions.emplace_back(1, 1, 1);
  directions.emplace_back(-1, 1, -1);
  return directions;
}

// FCL's findExtremeVertex against a scan of all vertices, in many directions.
void expectSupportMatchesBruteForce(const fcl::Convexd& convex, unsigned seed) {
  const std::vector<Eigen::Vector3d>& vertices = convex.getVertices();
  double scale = 0.0;
  for (const auto& v : vertices) scale = std::max(scale, v.norm());
  int mismatches = 0;
  for (const auto& direction : randomDirections(5000, seed)) {
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& v : vertices) best = std::max(best, direction.dot(v));
    const double found = direction.dot(convex.findExtremeVertex(direction));
    if (found < best - 1e-12 * scale * direction.norm()) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0) << "FCL's support walk missed the extreme vertex";
}

double distanceOf(const std::shared_ptr<fcl::CollisionGeometryd>& a, const fcl::Transform3d& X_WA,
                  const std::shared_ptr<fcl::CollisionGeometryd>& b, const fcl::Transform3d& X_WB,
                  fcl::GJKSolverType solver) {
  const fcl::CollisionObjectd object_a(a, X_WA);
  const fcl::CollisionObjectd object_b(b, X_WB);
  fcl::DistanceRequestd request;
  request.gjk_solver_type = solver;
  request.distance_tolerance = 1e-9;
  fcl::DistanceResultd result;
  fcl::distance(&object_a, &object_b, request, result);
  return result.min_distance;
}

const char* solverName(fcl::GJKSolverType solver) {
  return solver == fcl::GST_INDEP ? "GST_INDEP" : "GST_LIBCCD";
}

fcl::Transform3d pose(const Eigen::Vector3d& translation, const Eigen::AngleAxisd& rotation) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = rotation.toRotationMatrix();
  X.translation() = translation;
  return X;
}

TEST(FclShapes, ConvexCarriesTheHull) {
  const ConvexHull hull = computeConvexHull(sampledSphere(0.1, 12, 24));
  const auto convex = makeFclConvex(hull);
  EXPECT_EQ(convex->getVertices(), hull.vertices);
  EXPECT_EQ(convex->getFaceCount(), static_cast<int>(hull.triangles.size()));
  const std::vector<int>& faces = convex->getFaces();
  ASSERT_EQ(faces.size(), 4 * hull.triangles.size());
  for (std::size_t f = 0; f < hull.triangles.size(); ++f) {
    EXPECT_EQ(faces[4 * f], 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(faces[4 * f + 1 + k], hull.triangles[f][k]);
  }
  EXPECT_NEAR(convex->computeVolume(), 4.0 / 3.0 * kPi * 1e-3, 0.05 * 4.0 / 3.0 * kPi * 1e-3);
  EXPECT_LE(convex->aabb_local.max_.x(), 0.1 + 1e-12);
}

TEST(FclShapes, SupportWalkMatchesBruteForceOnSyntheticHulls) {
  // Many vertices (edge walk on), merged coplanar facets (a box with sampled faces), and a limited hull.
  const ConvexHull sphere = computeConvexHull(sampledSphere(0.1, 16, 32));
  ASSERT_GT(sphere.vertices.size(), 32u);
  expectSupportMatchesBruteForce(*makeFclConvex(sphere), 1);
  const ConvexHull box = computeConvexHull(sampledBox(Eigen::Vector3d(0.2, 0.3, 0.4), 2));
  expectSupportMatchesBruteForce(*makeFclConvex(box), 2);
  std::mt19937 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> blob;
  for (int i = 0; i < 3000; ++i) {
    blob.emplace_back(0.3 * normal(random), 0.1 * normal(random), 0.05 * normal(random));
  }
  const ConvexHull blob_hull = computeConvexHull(blob);
  expectSupportMatchesBruteForce(*makeFclConvex(blob_hull), 4);
  expectSupportMatchesBruteForce(*makeFclConvex(limitHullVertices(blob_hull, 48)), 5);
}

TEST(FclShapes, SupportWalkMatchesBruteForceOnUrHulls) {
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  unsigned seed = 10;
  for (const std::string robot : {"ur10e", "ur5"}) {
    for (const std::string mesh_name : {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"}) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
      const ConvexHull hull = computeConvexHull(mesh.vertices);
      expectSupportMatchesBruteForce(*makeFclConvex(hull), ++seed);
      expectSupportMatchesBruteForce(*makeFclConvex(limitHullVertices(hull, 64)), ++seed);
    }
  }
}

TEST(FclShapes, RejectsInvalidHulls) {
  ConvexHull cube = computeConvexHull(sampledBox(Eigen::Vector3d(1, 1, 1), 1));
  ASSERT_EQ(cube.vertices.size(), 8u);
  ConvexHull dented = cube;
  dented.vertices[0] *= 0.5;  // pulled towards the centre: the polytope is no longer convex
  EXPECT_THROW(makeFclConvex(dented), std::invalid_argument);
  ConvexHull inside_out = cube;
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  EXPECT_THROW(makeFclConvex(inside_out), std::invalid_argument);
  ConvexHull open = cube;
  open.triangles.pop_back();
  EXPECT_THROW(makeFclConvex(open), std::invalid_argument);
  ConvexHull out_of_range = cube;
  out_of_range.triangles[0][0] = 8;
  EXPECT_THROW(makeFclConvex(out_of_range), std::invalid_argument);
  EXPECT_THROW(makeFclConvex(ConvexHull{}), std::invalid_argument);
  EXPECT_THROW(makeFclMesh(TriangleMesh{}), std::invalid_argument);
}

TEST(FclShapes, SphereHullToBoxDistanceIsAnalytic) {
  // The hull's nearest vertex to the box face is the pole (r, 0, 0): the distance equals the sphere's.
  const double radius = 0.1;
  const auto sphere = makeFclConvex(computeConvexHull(sampledSphere(radius, 16, 32)));
  const Eigen::Vector3d box_size(0.2, 0.4, 0.6);
  const auto box = std::make_shared<fcl::Boxd>(box_size);
  for (const auto solver : {fcl::GST_INDEP, fcl::GST_LIBCCD}) {
    SCOPED_TRACE(solverName(solver));
    for (const double gap : {0.5, 0.05, 0.003}) {
      const Eigen::Vector3d p_WB(radius + gap + 0.5 * box_size.x(), 0.03, -0.07);
      EXPECT_NEAR(
          distanceOf(sphere, fcl::Transform3d::Identity(), box, pose(p_WB, Eigen::AngleAxisd::Identity()), solver), gap,
          1e-4)
          << "gap " << gap;
    }
    // The same pair moved and turned together: the distance is frame-independent.
    const Eigen::AngleAxisd R_WS(0.7, Eigen::Vector3d(1, 2, 3).normalized());
    const fcl::Transform3d X_WS = pose(Eigen::Vector3d(0.3, -0.2, 1.1), R_WS);
    const fcl::Transform3d X_SB =
        pose(Eigen::Vector3d(radius + 0.02 + 0.1, 0.03, -0.07), Eigen::AngleAxisd::Identity());
    EXPECT_NEAR(distanceOf(sphere, X_WS, box, X_WS * X_SB, solver), 0.02, 1e-4);
  }
}

TEST(FclShapes, BoxHullToBoxDistanceIsAnalytic) {
  // A box hull (8 vertices after qhull dropped the face samples) against fcl::Box.
  const Eigen::Vector3d hull_size(0.2, 0.3, 0.4);
  const auto box_hull = makeFclConvex(computeConvexHull(sampledBox(hull_size, 7)));
  ASSERT_EQ(box_hull->getVertices().size(), 8u);
  const Eigen::Vector3d box_size(0.1, 0.1, 0.1);
  const auto box = std::make_shared<fcl::Boxd>(box_size);
  struct Case {
    const char* name;
    fcl::Transform3d X_WH;  // the hull
    fcl::Transform3d X_WB;  // the box
    double distance;
  };
  const Eigen::AngleAxisd none = Eigen::AngleAxisd::Identity();
  const Eigen::AngleAxisd quarter_z(kPi / 4, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd tilted(0.4, Eigen::Vector3d(1, -1, 2).normalized());
  const std::vector<Case> cases = {
      // Face to face across x, with a sideways offset that keeps the faces overlapping.
      {"face-face", pose(Eigen::Vector3d::Zero(), none), pose(Eigen::Vector3d(0.1 + 0.07 + 0.05, 0.05, 0.1), none),
       0.07},
      // Corner region: gaps along all three axes combine as a vector.
      {"corner-corner", pose(Eigen::Vector3d::Zero(), none),
       pose(Eigen::Vector3d(0.1 + 0.03 + 0.05, 0.15 + 0.04 + 0.05, 0.2 + 0.12 + 0.05), none), 0.13},
      // The hull turned 45 degrees about z: its vertical edge (0.1, -0.15) turns to x = 0.25 / sqrt(2),
      // y = -0.035, and faces the box.
      {"edge-face", pose(Eigen::Vector3d::Zero(), quarter_z),
       pose(Eigen::Vector3d(0.25 / std::sqrt(2.0) + 0.02 + 0.05, 0.0, 0.0), none), 0.02},
      // Face to face again, with both turned together by an arbitrary rotation.
      {"face-face turned", pose(Eigen::Vector3d(0.2, 0.1, -0.3), tilted),
       pose(Eigen::Vector3d(0.2, 0.1, -0.3), tilted) * pose(Eigen::Vector3d(0.1 + 0.04 + 0.05, 0.02, 0.0), none),
       0.04}};
  for (const auto solver : {fcl::GST_INDEP, fcl::GST_LIBCCD}) {
    for (const auto& c : cases) {
      EXPECT_NEAR(distanceOf(box_hull, c.X_WH, box, c.X_WB, solver), c.distance, 1e-4)
          << c.name << " with " << solverName(solver);
    }
  }
}

// Exact distance between two convex polytopes given by their vertices (in one frame): the distance from the
// origin to the hull of all pairwise differences (their Minkowski difference). -1 when they overlap.
double referenceDistance(const std::vector<Eigen::Vector3d>& p_WA, const std::vector<Eigen::Vector3d>& p_WB) {
  std::vector<Eigen::Vector3d> differences;
  for (const auto& a : p_WA) {
    for (const auto& b : p_WB) differences.push_back(a - b);
  }
  const ConvexHull minkowski = computeConvexHull(differences);
  if (hullPlaneDistance(minkowski, Eigen::Vector3d::Zero()) <= 0.0) return -1.0;
  return hullDistance(minkowski, Eigen::Vector3d::Zero());
}

std::vector<Eigen::Vector3d> boxCorners(const Eigen::Vector3d& size, const fcl::Transform3d& X_WB) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.push_back(
        X_WB * Eigen::Vector3d((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5).cwiseProduct(size));
  }
  return corners;
}

TEST(FclShapes, ExactlyAlignedFacesWithLibccd) {
  // FCL issue #508, reproduced: convex vs box with exactly parallel facing faces, centred on each other.
  // GST_INDEP is right; FCL 0.7's GST_LIBCCD overestimates (0.817 m for 0.65 m: unsafe for collision
  // avoidance). A turn about the faces' normal keeps the faces parallel and the error (0.795 m after 0.7
  // rad); a generic turn of 1e-9 rad or a lateral shift of 1e-6 m removes it.
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? 0.25 : -0.25, (i & 2) ? 0.25 : -0.25, (i & 4) ? 0.25 : -0.25);
  }
  const auto cube = makeFclConvex(computeConvexHull(corners));
  const auto box = std::make_shared<fcl::Boxd>(0.2, 0.2, 0.2);
  const fcl::Transform3d X_WC = fcl::Transform3d::Identity();
  const fcl::Transform3d X_WB = pose(Eigen::Vector3d(0, 0, 1.0), Eigen::AngleAxisd::Identity());
  EXPECT_NEAR(distanceOf(cube, X_WC, box, X_WB, fcl::GST_INDEP), 0.65, 1e-9);
  const fcl::Transform3d X_WB_turned =
      pose(Eigen::Vector3d(0, 0, 1.0), Eigen::AngleAxisd(1e-9, Eigen::Vector3d(1, 2, 3).normalized()));
  EXPECT_NEAR(distanceOf(cube, X_WC, box, X_WB_turned, fcl::GST_LIBCCD), 0.65, 1e-6);
  const double libccd_aligned = distanceOf(cube, X_WC, box, X_WB, fcl::GST_LIBCCD);
  const double libccd_spun =
      distanceOf(cube, X_WC, box, pose(Eigen::Vector3d(0, 0, 1.0), Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                 fcl::GST_LIBCCD);
  if (std::abs(libccd_aligned - 0.65) > 1e-6 || std::abs(libccd_spun - 0.65) > 1e-6) {
    std::cout << "[ known    ] FCL #508: GST_LIBCCD gives " << libccd_aligned << " m (" << libccd_spun
              << " m with the box spun 0.3 rad about the normal) for 0.65 m; GST_INDEP is right\n";
  }

  // The same happens with the embedded meshes, whose faces are axis-aligned in the mesh frame: a box straight
  // out of wrist3's flange face, 0.3 m away (the face holds the box's footprint, so 0.3 m is exact).
  const TriangleMesh wrist3 = embeddedLinkMesh("ur10e", "wrist3");
  const auto flange_link = makeFclConvex(ConvexHull{wrist3.vertices, wrist3.triangles});
  const auto small_box = std::make_shared<fcl::Boxd>(0.1, 0.1, 0.1);
  const fcl::Transform3d X_MB = pose(Eigen::Vector3d(0, 0.1168 + 0.3 + 0.05, 0), Eigen::AngleAxisd::Identity());
  EXPECT_NEAR(distanceOf(flange_link, X_WC, small_box, X_MB, fcl::GST_INDEP), 0.3, 1e-9);
  const double libccd_flange = distanceOf(flange_link, X_WC, small_box, X_MB, fcl::GST_LIBCCD);
  if (std::abs(libccd_flange - 0.3) > 1e-6) {
    std::cout << "[ known    ] GST_LIBCCD gives " << libccd_flange << " m for 0.3 m from the wrist3 flange face\n";
  }
}

TEST(FclShapes, GenericPosesAgainstMinkowskiReference) {
  // Link hulls (embedded ones, and UR's limited to 64 vertices when ../shared is there) against random boxes
  // in random poses, both solvers against the exact Minkowski-difference distance. Measured: libccd exact to
  // 1e-8 m in generic poses; GST_INDEP off by more than 0.1 mm in about 1 case in 500, by up to 8.6 mm here,
  // overestimating (the same for distance_tolerance 1e-6..1e-9). The bounds below record that, not a wish.
  std::vector<std::pair<std::string, ConvexHull>> hulls;
  for (const auto& robot : embeddedRobotNames()) {
    for (const auto& mesh_name : embeddedLinkMeshNames()) {
      const TriangleMesh mesh = embeddedLinkMesh(robot, mesh_name);
      hulls.emplace_back("embedded " + robot + "/" + mesh_name, ConvexHull{mesh.vertices, mesh.triangles});
    }
  }
  const std::string dir = urDescriptionDir();
  if (!dir.empty()) {
    for (const std::string robot : {"ur10e", "ur5"}) {
      for (const auto& mesh_name : embeddedLinkMeshNames()) {
        const TriangleMesh mesh = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
        hulls.emplace_back("UR " + robot + "/" + mesh_name, limitHullVertices(computeConvexHull(mesh.vertices), 64));
      }
    }
  }
  std::mt19937 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> size(0.02, 0.5);
  auto randomRotation = [&] {
    return Eigen::Quaterniond(normal(random), normal(random), normal(random), normal(random)).normalized();
  };
  int cases = 0;
  int indep_off = 0;
  double libccd_worst = 0.0;
  double indep_worst = 0.0;
  double indep_worst_over = 0.0;  // largest overestimate (reported distance too large: the unsafe side)
  for (const auto& [name, hull] : hulls) {
    const auto convex = makeFclConvex(hull);
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::Vector3d box_size(size(random), size(random), size(random));
      const auto box = std::make_shared<fcl::Boxd>(box_size);
      fcl::Transform3d X_WA = fcl::Transform3d::Identity();
      X_WA.linear() = randomRotation().toRotationMatrix();
      fcl::Transform3d X_WB = fcl::Transform3d::Identity();
      X_WB.linear() = randomRotation().toRotationMatrix();
      X_WB.translation() =
          (0.3 + size(random)) * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
      std::vector<Eigen::Vector3d> p_WA;
      for (const auto& v : hull.vertices) p_WA.push_back(X_WA * v);
      const double reference = referenceDistance(p_WA, boxCorners(box_size, X_WB));
      if (reference < 0.0) continue;  // overlapping: distance -1 by FCL's convention, not compared
      ++cases;
      const double libccd_error = std::abs(distanceOf(convex, X_WA, box, X_WB, fcl::GST_LIBCCD) - reference);
      const double indep_signed_error = distanceOf(convex, X_WA, box, X_WB, fcl::GST_INDEP) - reference;
      EXPECT_LT(libccd_error, 1e-6) << name << " trial " << trial;
      EXPECT_LT(std::abs(indep_signed_error), 2e-2) << name << " trial " << trial;
      libccd_worst = std::max(libccd_worst, libccd_error);
      indep_worst = std::max(indep_worst, std::abs(indep_signed_error));
      indep_worst_over = std::max(indep_worst_over, indep_signed_error);
      if (std::abs(indep_signed_error) > 1e-4) ++indep_off;
    }
  }
  EXPECT_LE(indep_off, cases / 50);
  std::cout << "[ distance ] " << cases << " generic pairs: libccd worst error " << libccd_worst
            << " m; GST_INDEP worst " << indep_worst << " m (largest overestimate " << indep_worst_over
            << " m), off by more than 0.1 mm in " << indep_off << "\n";
}

TEST(FclShapes, MeshObstacleDistance) {
  // Two disjoint unit-size cubes in one (non-convex) mesh; a sphere between them, nearer to the left one.
  TriangleMesh mesh;
  for (const double x0 : {0.0, 2.0}) {
    const int first = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i < 8; ++i) mesh.vertices.emplace_back(x0 + (i & 1), (i >> 1) & 1, (i >> 2) & 1);
    const std::vector<std::array<int, 3>> cube = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (const auto& t : cube) mesh.triangles.push_back({first + t[0], first + t[1], first + t[2]});
  }
  const auto obstacle = makeFclMesh(mesh);
  EXPECT_EQ(obstacle->num_tris, 24);
  const auto sphere = std::make_shared<fcl::Sphered>(0.2);
  for (const auto solver : {fcl::GST_INDEP, fcl::GST_LIBCCD}) {
    SCOPED_TRACE(solverName(solver));
    const fcl::Transform3d X_WS = pose(Eigen::Vector3d(1.4, 0.5, 0.5), Eigen::AngleAxisd::Identity());
    EXPECT_NEAR(distanceOf(obstacle, fcl::Transform3d::Identity(), sphere, X_WS, solver), 0.4 - 0.2, 1e-4);
    const fcl::Transform3d X_WS_corner = pose(Eigen::Vector3d(-0.3, -0.4, 0.5), Eigen::AngleAxisd::Identity());
    EXPECT_NEAR(distanceOf(obstacle, fcl::Transform3d::Identity(), sphere, X_WS_corner, solver), 0.5 - 0.2, 1e-4);
  }
}

}  // namespace
}  // namespace cdik::core
