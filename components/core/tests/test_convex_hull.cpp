// computeConvexHull and limitHullVertices: containment of every input point, a closed outward-oriented
// convex triangle mesh, degenerate input (duplicates, flat, collinear, too few points), independent qhull
// contexts, and the vertex limit keeping containment. UR's collision meshes are used when ../shared is there.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/mesh_io.hpp"

namespace cdik::core {
namespace {

// The UR description folder of ../shared, or "" when absent (the environment variable wins over the
// compile definition, so a moved checkout can point at the data).
std::string urDescriptionDir() {
  const char* from_environment = std::getenv("CDIK_SHARED_DIR");
  const std::string shared = from_environment != nullptr ? from_environment : CDIK_SHARED_DIR;
  const std::string dir = shared + "/data/ur_description";
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

const std::vector<std::string> kRobots = {"ur10e", "ur5"};
const std::vector<std::string> kMeshes = {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"};

double extentOf(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lowest = points.front();
  Eigen::Vector3d highest = points.front();
  for (const auto& p : points) {
    lowest = lowest.cwiseMin(p);
    highest = highest.cwiseMax(p);
  }
  return (highest - lowest).norm();
}

double signedVolume(const ConvexHull& hull) {
  double six_volume = 0.0;
  for (const auto& t : hull.triangles) {
    six_volume += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

// Closed 2-manifold with outward, consistent orientation; convex; every vertex used; Euler characteristic 2.
void expectWellFormedHull(const ConvexHull& hull) {
  ASSERT_GE(hull.vertices.size(), 4u);
  std::map<std::pair<int, int>, int> directed_edge_count;
  std::vector<bool> used(hull.vertices.size(), false);
  for (const auto& t : hull.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(hull.vertices.size()));
      used[t[k]] = true;
      ++directed_edge_count[{t[k], t[(k + 1) % 3]}];
    }
  }
  for (const auto& [edge, count] : directed_edge_count) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " traversed twice the same way";
    EXPECT_EQ(directed_edge_count.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " has no opposite: the mesh is open";
  }
  for (std::size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "vertex " << i << " is on no triangle";
  const auto V = static_cast<long>(hull.vertices.size());
  const auto F = static_cast<long>(hull.triangles.size());
  const auto E = static_cast<long>(directed_edge_count.size()) / 2;
  EXPECT_EQ(V - E + F, 2) << "V " << V << " E " << E << " F " << F;
  EXPECT_GT(signedVolume(hull), 0.0) << "triangles are oriented inward";
  const double tolerance = 1e-9 * extentOf(hull.vertices);
  for (const auto& v : hull.vertices) EXPECT_LE(hullPlaneDistance(hull, v), tolerance) << "not convex";
}

void expectContains(const ConvexHull& hull, const std::vector<Eigen::Vector3d>& points, double tolerance) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& p : points) worst = std::max(worst, hullPlaneDistance(hull, p));
  EXPECT_LE(worst, tolerance) << "a point lies " << worst << " outside the hull";
}

std::vector<Eigen::Vector3d> cubeCorners(double half_size) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? half_size : -half_size, (i & 2) ? half_size : -half_size,
                         (i & 4) ? half_size : -half_size);
  }
  return corners;
}

std::vector<Eigen::Vector3d> sphereCloud(std::size_t count, double radius, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < count; ++i) {
    points.push_back(radius * Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized());
  }
  return points;
}

TEST(ConvexHull, CubeCornersAndFaceCentres) {
  std::vector<Eigen::Vector3d> points = cubeCorners(0.5);
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-0.5, 0.5}) {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      centre[axis] = side;
      points.push_back(centre);
    }
  }
  points.push_back(Eigen::Vector3d::Zero());
  const ConvexHull hull = computeConvexHull(points);
  expectWellFormedHull(hull);
  EXPECT_EQ(hull.vertices.size(), 8u) << "face centres are not extreme points";
  EXPECT_EQ(hull.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(hull), 1.0, 1e-12);
  expectContains(hull, points, 1e-12);
}

TEST(ConvexHull, PointDistances) {
  const ConvexHull cube = computeConvexHull(cubeCorners(0.5));
  EXPECT_DOUBLE_EQ(hullDistance(cube, Eigen::Vector3d(0.1, 0.2, -0.3)), 0.0);
  EXPECT_NEAR(hullPlaneDistance(cube, Eigen::Vector3d(0.1, 0.2, -0.3)), -0.2, 1e-15);
  EXPECT_NEAR(hullDistance(cube, Eigen::Vector3d(2.0, 0.1, 0.0)), 1.5, 1e-15);             // face region
  EXPECT_NEAR(hullDistance(cube, Eigen::Vector3d(1.5, 1.5, 0.0)), std::sqrt(2.0), 1e-15);  // edge region
  EXPECT_NEAR(hullDistance(cube, Eigen::Vector3d(1.5, 1.5, 1.5)), std::sqrt(3.0), 1e-15);  // corner region
  // The plane distance is only a lower bound off the faces.
  EXPECT_NEAR(hullPlaneDistance(cube, Eigen::Vector3d(1.5, 1.5, 1.5)), 1.0, 1e-15);
}

TEST(ConvexHull, DuplicatePointsAreHarmless) {
  std::vector<Eigen::Vector3d> points;
  for (int copy = 0; copy < 3; ++copy) {
    for (const auto& corner : cubeCorners(0.2)) points.push_back(corner);
  }
  std::mt19937 random(7);
  std::uniform_real_distribution<double> inside(-0.2, 0.2);
  for (int i = 0; i < 50; ++i) points.emplace_back(inside(random), inside(random), inside(random));
  const ConvexHull hull = computeConvexHull(points);
  expectWellFormedHull(hull);
  EXPECT_EQ(hull.vertices.size(), 8u);
  expectContains(hull, points, 1e-12);
}

TEST(ConvexHull, RandomSphereCloud) {
  const std::vector<Eigen::Vector3d> points = sphereCloud(2000, 0.1, 1);
  const ConvexHull hull = computeConvexHull(points);
  expectWellFormedHull(hull);
  expectContains(hull, points, 1e-9 * 0.2);
  EXPECT_GT(hull.vertices.size(), 1900u);  // points on a sphere are (nearly all) extreme
}

TEST(ConvexHull, FlatCloudIsThickened) {
  // A tilted planar patch, including a grid (many collinear and cocircular points): a flat mesh.
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const Eigen::Vector3d u = normal.unitOrthogonal();
  const Eigen::Vector3d w = normal.cross(u);
  const Eigen::Vector3d origin(1.0, 2.0, 0.5);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) points.push_back(origin + 0.03 * i * u + 0.02 * j * w);
  }
  const ConvexHull hull = computeConvexHull(points);
  expectWellFormedHull(hull);
  expectContains(hull, points, 1e-12);
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -lowest;
  for (const auto& v : hull.vertices) {
    lowest = std::min(lowest, normal.dot(v - origin));
    highest = std::max(highest, normal.dot(v - origin));
  }
  EXPECT_NEAR(highest - lowest, 1e-6, 1e-9) << "the slab is 1e-6 m thick";
  EXPECT_EQ(hull.vertices.size(), 8u) << "a rectangle thickened into a box";
}

TEST(ConvexHull, CollinearCloudIsThickened) {
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) points.push_back(Eigen::Vector3d(0.1, 0.2, 0.3) + 0.01 * i * direction);
  const ConvexHull hull = computeConvexHull(points);
  expectWellFormedHull(hull);
  expectContains(hull, points, 1e-12);
  EXPECT_EQ(hull.vertices.size(), 8u) << "a segment thickened into a thin square prism";
}

TEST(ConvexHull, RejectsTooFewOrCoincidentOrNonFinitePoints) {
  EXPECT_THROW(computeConvexHull({}), std::invalid_argument);
  EXPECT_THROW(computeConvexHull({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}),
               std::invalid_argument);
  EXPECT_THROW(computeConvexHull(std::vector<Eigen::Vector3d>(10, Eigen::Vector3d(1, 2, 3))), std::invalid_argument);
  std::vector<Eigen::Vector3d> with_nan = cubeCorners(1.0);
  with_nan[3].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(computeConvexHull(with_nan), std::invalid_argument);
  try {
    computeConvexHull({Eigen::Vector3d::Zero()});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("at least 4 points"), std::string::npos) << error.what();
  }
}

TEST(ConvexHull, IndependentContextsRunConcurrently) {
  // One qhT per call, no global state: hulls computed on four threads at once equal the sequential ones.
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  for (unsigned seed = 0; seed < 4; ++seed) clouds.push_back(sphereCloud(3000, 0.1 + 0.01 * seed, 100 + seed));
  std::vector<ConvexHull> sequential;
  for (const auto& cloud : clouds) sequential.push_back(computeConvexHull(cloud));
  std::vector<ConvexHull> concurrent(clouds.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    threads.emplace_back([&, i] {
      for (int repeat = 0; repeat < 5; ++repeat) concurrent[i] = computeConvexHull(clouds[i]);
    });
  }
  for (auto& thread : threads) thread.join();
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    EXPECT_EQ(concurrent[i].vertices, sequential[i].vertices);
    EXPECT_EQ(concurrent[i].triangles, sequential[i].triangles);
  }
}

TEST(ConvexHull, ContainsEveryVertexOfTheUrMeshes) {
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  for (const auto& robot : kRobots) {
    for (const auto& mesh_name : kMeshes) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
      const ConvexHull hull = computeConvexHull(mesh.vertices);
      expectWellFormedHull(hull);
      expectContains(hull, mesh.vertices, 1e-9 * extentOf(mesh.vertices));
      std::cout << "[ hull     ] " << robot << "/" << mesh_name << ": " << mesh.vertices.size() << " mesh vertices, "
                << hull.vertices.size() << " hull vertices\n";
    }
  }
}

TEST(LimitHullVertices, KeepsContainmentOnASphereCloud) {
  const std::vector<Eigen::Vector3d> points = sphereCloud(1500, 0.1, 3);
  const ConvexHull hull = computeConvexHull(points);
  for (const std::size_t limit : {4u, 8u, 32u, 64u, 200u}) {
    SCOPED_TRACE("limit " + std::to_string(limit));
    double margin = -1.0;
    const ConvexHull reduced = limitHullVertices(hull, limit, &margin);
    EXPECT_LE(reduced.vertices.size(), limit);
    expectWellFormedHull(reduced);
    expectContains(reduced, points, 1e-9 * 0.2);
    EXPECT_GE(margin, 0.0);
    // The margin is the largest distance of the result from the original hull, reached at a vertex.
    double reach = 0.0;
    for (const auto& v : reduced.vertices) reach = std::max(reach, hullDistance(hull, v));
    EXPECT_NEAR(reach, margin, 1e-12);
    std::cout << "[ limit    ] sphere r 0.1 m, " << hull.vertices.size() << " -> " << reduced.vertices.size()
              << " vertices, added margin " << margin * 1e3 << " mm\n";
  }
}

TEST(LimitHullVertices, ReturnsSmallHullsUnchangedAndRejectsTinyLimits) {
  const ConvexHull cube = computeConvexHull(cubeCorners(1.0));
  double margin = -1.0;
  const ConvexHull same = limitHullVertices(cube, 8, &margin);
  EXPECT_EQ(same.vertices, cube.vertices);
  EXPECT_EQ(same.triangles, cube.triangles);
  EXPECT_EQ(margin, 0.0);
  EXPECT_THROW(limitHullVertices(cube, 3), std::invalid_argument);
}

TEST(LimitHullVertices, KeepsContainmentOnTheUrMeshes) {
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  for (const auto& robot : kRobots) {
    for (const auto& mesh_name : kMeshes) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
      const ConvexHull hull = computeConvexHull(mesh.vertices);
      for (const std::size_t limit : {32u, 64u}) {
        double margin = -1.0;
        const ConvexHull reduced = limitHullVertices(hull, limit, &margin);
        EXPECT_LE(reduced.vertices.size(), limit);
        expectWellFormedHull(reduced);
        expectContains(reduced, mesh.vertices, 1e-9 * extentOf(mesh.vertices));
        EXPECT_LT(margin, limit == 64u ? 0.006 : 0.012) << "measured 0.1-5.1 mm at 64, 3.2-10.7 mm at 32";
        std::cout << "[ limit    ] " << robot << "/" << mesh_name << ": " << hull.vertices.size() << " -> "
                  << reduced.vertices.size() << " vertices, added margin " << margin * 1e3 << " mm\n";
      }
    }
  }
}

}  // namespace
}  // namespace cdik::core
