// The project's convex-box GJK against libccd (FCL's allocating solver, right on these pairs) and against FCL's
// allocation-free GST_INDEP, which it must never exceed (INDEP stops early: its distances are upper bounds).
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include <random>

#include "cdik/obstacles/convex_box_distance.hpp"
#include "support/query_fixtures.hpp"

namespace cdik::obstacles {
namespace {

double fclDistance(const fcl::CollisionGeometryd& body, const Eigen::Isometry3d& X_MG, const Eigen::Vector3d& center,
                   const Eigen::Vector3d& half, fcl::GJKSolverType solver) {
  const fcl::Boxd box(2.0 * half);
  fcl::Transform3d X_MB = fcl::Transform3d::Identity();
  X_MB.translation() = center;
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.linear() = X_MG.linear();
  X.translation() = X_MG.translation();
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-9, solver);
  fcl::DistanceResultd result;
  fcl::distance(&box, X_MB, &body, X, request, result);
  return result.min_distance;
}

void compareOnRandomPoses(const fcl::CollisionGeometryd& body, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> coordinate(-0.4, 0.4);
  std::uniform_real_distribution<double> size(0.01, 0.5);
  std::normal_distribution<double> gaussian;
  int compared = 0;
  int overlapping = 0;
  double worst_indep_excess = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    Eigen::Isometry3d X_MG = Eigen::Isometry3d::Identity();
    X_MG.linear() = Eigen::Quaterniond(gaussian(random), gaussian(random), gaussian(random), gaussian(random))
                        .normalized()
                        .toRotationMatrix();
    X_MG.translation() = Eigen::Vector3d(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d center(coordinate(random), coordinate(random), coordinate(random));
    const Eigen::Vector3d half(size(random) / 2, size(random) / 2, size(random) / 2);
    const ConvexBoxResult mine = convexBoxDistance(body, X_MG, center, half);
    const double reference = fclDistance(body, X_MG, center, half, fcl::GST_LIBCCD);
    if (!(reference > 1e-7)) {
      ++overlapping;
      EXPECT_LT(mine.distance, 1e-6) << "trial " << trial;
      continue;
    }
    ++compared;
    ASSERT_NEAR(mine.distance, reference, 1e-6) << "trial " << trial << " after " << mine.iterations << " iterations";
    // The points: on the box (inside its extent), and as far apart as the distance.
    EXPECT_NEAR((mine.p_body_M - mine.p_box_M).norm(), mine.distance, 1e-9);
    EXPECT_TRUE(((mine.p_box_M - center).cwiseAbs() - half).maxCoeff() < 1e-9);
    const double indep = fclDistance(body, X_MG, center, half, fcl::GST_INDEP);
    EXPECT_LE(mine.distance, indep + 1e-6) << "trial " << trial;
    worst_indep_excess = std::max(worst_indep_excess, indep - mine.distance);
  }
  EXPECT_GT(compared, 1500);
  EXPECT_GT(overlapping, 50);
  ::testing::Test::RecordProperty("worst_fcl_indep_excess_um", static_cast<int>(1e6 * worst_indep_excess));
}

TEST(ConvexBoxDistance, LinkHullEqualsLibccd) {
  compareOnRandomPoses(*testing::linkHull(0.3, 0.05), 1);
}

TEST(ConvexBoxDistance, PrimitivesEqualLibccd) {
  compareOnRandomPoses(fcl::Boxd(0.1, 0.04, 0.2), 2);
  compareOnRandomPoses(fcl::Sphered(0.05), 3);
  compareOnRandomPoses(fcl::Cylinderd(0.04, 0.25), 4);
}

TEST(ConvexBoxDistance, FacesParallelToTheBox) {
  // A box body exactly face to face with the box, a case that makes flat simplices.
  const fcl::Boxd body(0.1, 0.1, 0.1);
  for (int k = 0; k < 100; ++k) {
    Eigen::Isometry3d X_MG = Eigen::Isometry3d::Identity();
    X_MG.translation() = Eigen::Vector3d(0.01 * k - 0.5, 0.003 * k, 0.05 + 0.2 + 0.001 * k);
    const ConvexBoxResult result =
        convexBoxDistance(body, X_MG, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.3, 0.3, 0.2));
    const double expected_z = 0.001 * k;
    const double dx = std::max(0.0, std::abs(X_MG.translation().x()) - 0.35);
    EXPECT_NEAR(result.distance, std::hypot(dx, expected_z), 1e-9) << k;
  }
}

}  // namespace
}  // namespace cdik::obstacles
