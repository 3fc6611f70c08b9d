// The loop's query against merged boxes: exact against FCL's own octree distance, lower bounds beyond the
// range, penetration, and contact normals that stay put at voxel seams, edges and corners.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>

#include <random>

#include "support/query_fixtures.hpp"

namespace cdik::obstacles {
namespace {

using testing::fieldOf;
using testing::linkHull;
using testing::snapshotOf;

fcl::Transform3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = p;
  return X;
}

struct Query {
  std::array<core::ObstacleHit, 4> hits;
  int count = 0;
  double nearest = 0.0;
};

Query queryOf(const ObstacleSnapshot& snapshot, const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
              double radius, double max_distance) {
  Query q;
  q.count =
      snapshot.closestObstacles(geometry, X_SG, X_SG.translation(), radius, max_distance, q.hits.data(), 4, q.nearest);
  return q;
}

/// Clutter (random occupied voxels in a cloud), a wall and a pruned block: the kinds of structure a map has.
std::shared_ptr<octomap::OcTree> mixedTree(double resolution) {
  auto tree = std::make_shared<octomap::OcTree>(resolution);
  testing::fillBox(*tree, {-0.6, 0.4, -0.4}, {0.6, 0.44, 0.6});
  testing::fillBox(*tree, {0.16, -0.48, -0.32}, {0.48, -0.16, 0.0});
  std::mt19937 random(5);
  std::uniform_real_distribution<float> coordinate(-0.5f, 0.5f);
  for (int i = 0; i < 150; ++i)
    tree->updateNode(octomap::point3d(coordinate(random), coordinate(random), coordinate(random) + 0.8f), true);
  return tree;
}

void expectMatchesFcl(const Eigen::Isometry3d& X_SM) {
  const auto tree = mixedTree(0.04);
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(*tree, X_SM));
  const auto link = linkHull(0.3, 0.05);
  const double radius = 0.2;
  const double max_distance = 0.25;
  std::mt19937 random(9);
  std::uniform_real_distribution<double> coordinate(-0.8, 0.8);
  std::normal_distribution<double> gaussian;
  int compared = 0;
  int bounded = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d p_S =
        X_SM * Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random) + 0.3);
    const Eigen::Quaterniond q_SG =
        Eigen::Quaterniond(gaussian(random), gaussian(random), gaussian(random), gaussian(random)).normalized();
    const fcl::Transform3d X_SG = pose(p_S, q_SG);
    const double exact = testing::fclOctreeDistance(tree, X_SM, *link, X_SG);
    if (!(exact > 0.0)) continue;  // overlapping: FCL reports no distance without signed distance
    const Query q = queryOf(snapshot, *link, X_SG, radius, max_distance);
    if (exact <= max_distance) {
      ++compared;
      ASSERT_NEAR(q.nearest, exact, 1e-5) << "trial " << trial;
      ASSERT_GE(q.count, 1);
      double smallest = std::numeric_limits<double>::infinity();
      for (int h = 0; h < q.count; ++h) {
        const core::ObstacleHit& hit = q.hits[static_cast<std::size_t>(h)];
        EXPECT_NEAR(hit.normal_S.norm(), 1.0, 1e-9);
        EXPECT_NEAR((hit.p_SoA_S - hit.p_SoB_S).norm(), hit.distance, 1e-7);
        EXPECT_NEAR((hit.p_SoA_S - hit.p_SoB_S).dot(hit.normal_S), hit.distance, 1e-7);
        EXPECT_LE(hit.distance, max_distance);
        smallest = std::min(smallest, hit.distance);
      }
      EXPECT_NEAR(smallest, exact, 1e-5);
    } else {
      ++bounded;
      EXPECT_EQ(q.count, 0);
      EXPECT_GT(q.nearest, max_distance);
      EXPECT_LE(q.nearest, exact + 1e-9) << "not a lower bound";
    }
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(bounded, 100);
}

TEST(BoxField, DistancesEqualFclOctreeDistance) {
  expectMatchesFcl(Eigen::Isometry3d::Identity());
}

TEST(BoxField, RotatedAndShiftedMapEqualsFcl) {
  Eigen::Isometry3d X_SM = Eigen::Isometry3d::Identity();
  X_SM.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X_SM.translation() = Eigen::Vector3d(0.3, -1.2, 0.5);
  expectMatchesFcl(X_SM);
}

TEST(BoxField, FarBodyGetsALowerBoundAndNoHits) {
  const auto tree = mixedTree(0.04);
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(*tree));
  const fcl::Sphered ball(0.05);
  const Query q = queryOf(snapshot, ball, pose({3.0, 0.0, 0.0}), 0.05, 0.02);
  EXPECT_EQ(q.count, 0);
  EXPECT_GT(q.nearest, 0.02);
  EXPECT_LE(q.nearest, testing::fclOctreeDistance(tree, Eigen::Isometry3d::Identity(), ball, pose({3.0, 0.0, 0.0})));
}

TEST(BoxField, EmptyMapHasNothing) {
  octomap::OcTree tree(0.05);
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(tree));
  const fcl::Sphered ball(0.05);
  const Query q = queryOf(snapshot, ball, pose({0, 0, 0}), 0.05, 0.02);
  EXPECT_EQ(q.count, 0);
  EXPECT_TRUE(std::isinf(q.nearest));
}

TEST(BoxField, PenetrationPushesOutAlongTheFaceOfLeastOverlap) {
  octomap::OcTree tree(0.02);
  testing::fillBox(tree, {-0.2, -0.2, -0.2}, {0.2, 0.2, 0.0});  // top face at z = 0
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(tree));
  const fcl::Boxd body(0.1, 0.1, 0.1);
  const Query q = queryOf(snapshot, body, pose({0.03, -0.05, 0.03}), 0.09, 0.02);  // 2 cm deep
  ASSERT_GE(q.count, 1);
  const core::ObstacleHit& hit = q.hits[0];
  EXPECT_NEAR(hit.distance, -0.02, 1e-9);
  EXPECT_TRUE(hit.normal_S.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((hit.p_SoB_S - hit.p_SoA_S).isApprox(0.02 * Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(hit.p_SoB_S.z(), 0.0, 1e-12);
  EXPECT_NEAR(q.nearest, -0.02, 1e-9);
}

TEST(BoxField, NormalsStayOnTheFaceAcrossVoxelSeams) {
  // A wall facing +x whose back is ragged, so its front face is made of many coplanar boxes.
  octomap::OcTree tree(0.02);
  testing::fillBox(tree, {-0.04, -0.4, -0.4}, {0.0, 0.4, 0.4});
  std::mt19937 random(2);
  std::uniform_real_distribution<float> coordinate(-0.39f, 0.39f);
  for (int i = 0; i < 120; ++i) tree.updateNode(octomap::point3d(-0.05f, coordinate(random), coordinate(random)), true);
  const auto field = fieldOf(tree);
  ASSERT_GT(field->boxes().size(), 10u) << "the front face should be split into several boxes";
  const ObstacleSnapshot snapshot = snapshotOf(field);
  const auto link = linkHull(0.2, 0.04);
  const Eigen::Quaterniond upright(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  for (int step = 0; step <= 200; ++step) {
    // Slides diagonally across seams at 1 mm steps, 12 mm off the face.
    const double s = -0.1 + 0.001 * step;
    const fcl::Transform3d X_SG = pose({0.04 + 0.012, s, 0.5 * s}, upright);
    const Query q = queryOf(snapshot, *link, X_SG, 0.15, 0.03);
    ASSERT_GE(q.count, 1) << step;
    for (int h = 0; h < q.count; ++h) {
      const core::ObstacleHit& hit = q.hits[static_cast<std::size_t>(h)];
      ASSERT_TRUE(hit.normal_S.isApprox(Eigen::Vector3d::UnitX(), 1e-6))
          << "step " << step << " normal " << hit.normal_S.transpose();
    }
    ASSERT_NEAR(q.nearest, 0.012, 1e-6) << step;
  }
}

TEST(BoxField, ConcaveCornerGivesBothFacesAtEveryStep) {
  // Floor (top at z = 0) and wall (face at x = 0) meeting along y, made of voxels.
  octomap::OcTree tree(0.02);
  testing::fillBox(tree, {-0.3, -0.3, -0.1}, {0.3, 0.3, 0.0});
  testing::fillBox(tree, {-0.3, -0.3, 0.0}, {0.0, 0.3, 0.3});
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(tree));
  const fcl::Sphered ball(0.03);
  for (int step = 0; step <= 100; ++step) {
    const double y = -0.1 + 0.002 * step;
    const Query q = queryOf(snapshot, ball, pose({0.03 + 0.01, y, 0.03 + 0.012}), 0.03, 0.03);
    bool floor = false;
    bool wall = false;
    for (int h = 0; h < q.count; ++h) {
      const core::ObstacleHit& hit = q.hits[static_cast<std::size_t>(h)];
      floor = floor || hit.normal_S.isApprox(Eigen::Vector3d::UnitZ(), 1e-6);
      wall = wall || hit.normal_S.isApprox(Eigen::Vector3d::UnitX(), 1e-6);
    }
    ASSERT_TRUE(floor && wall) << "step " << step << ": " << q.count << " hits";
    ASSERT_NEAR(q.nearest, 0.01, 1e-6);
  }
}

TEST(BoxField, NormalTurnsSmoothlyOverAConvexVoxelEdge) {
  octomap::OcTree tree(0.02);
  testing::fillBox(tree, {-0.2, -0.2, -0.2}, {0.0, 0.2, 0.0});  // edge along y at x = 0, z = 0
  const ObstacleSnapshot snapshot = snapshotOf(fieldOf(tree));
  const fcl::Sphered ball(0.03);
  Eigen::Vector3d previous = Eigen::Vector3d::Zero();
  for (int step = 0; step <= 90; ++step) {
    const double angle = M_PI / 2 * step / 90.0;  // from above the top face to beside the side face
    const Eigen::Vector3d p(0.045 * std::sin(angle), 0.013 * step / 90.0, 0.045 * std::cos(angle));
    const Query q = queryOf(snapshot, ball, pose(p), 0.03, 0.03);
    ASSERT_GE(q.count, 1);
    const Eigen::Vector3d normal = q.hits[0].normal_S;
    EXPECT_NEAR(q.nearest, 0.015, 1e-6);
    if (step > 0) {
      EXPECT_LT(std::acos(std::min(1.0, normal.dot(previous))), 2.0 * M_PI / 180.0) << "step " << step;
    }
    previous = normal;
  }
}

TEST(BoxField, DenseCloudOverflowsTheCandidatesSafely) {
  // A checkerboard of 1 cm voxels (nothing merges): hundreds of boxes within range of a large body.
  auto tree = std::make_shared<octomap::OcTree>(0.01);
  for (int x = 0; x < 30; ++x) {
    for (int y = 0; y < 30; ++y) {
      for (int z = 0; z < 10; ++z) {
        if ((x + y + z) % 2 == 0) tree->updateNode(octomap::OcTreeKey(32768 + x, 32768 + y, 32768 + z), true);
      }
    }
  }
  const auto field = fieldOf(*tree);
  ASSERT_GT(field->boxes().size(), 2000u);
  const ObstacleSnapshot snapshot = snapshotOf(field);
  const fcl::Boxd slab(0.3, 0.3, 0.02);
  const fcl::Transform3d X_SG = pose({0.15, 0.15, 0.1 + 0.01 + 0.004});  // 4 mm above the cloud
  const Query q = queryOf(snapshot, slab, X_SG, 0.22, 0.1);
  const double exact = testing::fclOctreeDistance(tree, Eigen::Isometry3d::Identity(), slab, X_SG);
  ASSERT_GE(q.count, 1);
  EXPECT_LE(q.nearest, exact + 1e-9);
  double smallest = std::numeric_limits<double>::infinity();
  for (int h = 0; h < q.count; ++h) smallest = std::min(smallest, q.hits[static_cast<std::size_t>(h)].distance);
  EXPECT_NEAR(smallest, exact, 1e-6);
}

TEST(HitSet, KeepsTheNearestDistinctContacts) {
  std::array<core::ObstacleHit, 2> storage;
  HitSet set(storage.data(), 2, HitSelection{});
  auto hit = [](double d, const Eigen::Vector3d& n, const Eigen::Vector3d& p) {
    core::ObstacleHit h;
    h.distance = d;
    h.normal_S = n;
    h.p_SoA_S = p;
    h.p_SoB_S = p - d * n;
    return h;
  };
  set.offer(hit(0.02, Eigen::Vector3d::UnitZ(), {0, 0, 0}));
  set.offer(hit(0.015, Eigen::Vector3d::UnitZ(), {0.001, 0, 0}));  // the same contact, nearer: replaces it
  EXPECT_EQ(set.count(), 1);
  EXPECT_DOUBLE_EQ(storage[0].distance, 0.015);
  set.offer(hit(0.03, Eigen::Vector3d::UnitX(), {0, 0, 0}));  // another face
  EXPECT_EQ(set.count(), 2);
  EXPECT_TRUE(set.full());
  set.offer(hit(0.01, Eigen::Vector3d::UnitY(), {0, 0, 0}));  // nearer than the farthest: replaces it
  EXPECT_EQ(set.count(), 2);
  EXPECT_DOUBLE_EQ(set.farthest(), 0.015);
  set.offer(hit(0.05, -Eigen::Vector3d::UnitY(), {0, 0, 0}));  // farther than both: dropped
  EXPECT_DOUBLE_EQ(set.farthest(), 0.015);
}

}  // namespace
}  // namespace cdik::obstacles
