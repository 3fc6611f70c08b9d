// The distance kernel (core/distance) against the reference that shares no code with it (brute-force feature
// pairs with a separating-slab certificate), on random and adversarial pairs of every kind cdik checks. The
// distance benchmark (cdik-distance-check, deploy/bench.sh) runs the same pairs by the million.
#include <gtest/gtest.h>

#include <fcl/geometry/shape/box.h>

#include <cstdlib>

#include "cdik/core/distance/gjk_distance.hpp"
#include "cdik/core/distance/pair_distance.hpp"
#include "support/distance_cases.hpp"

namespace cdik::core {
namespace {

constexpr double kGuarantee = 1e-6;  // m: the kernel's stated bound on overestimate and error

class DistanceKernel : public ::testing::TestWithParam<testing::DistancePairKind> {};

TEST_P(DistanceKernel, MatchesTheReference) {
  testing::DistanceCases cases(7 + static_cast<unsigned>(GetParam()), CDIK_SHARED_DIR);
  testing::DistanceCaseStats stats;
  cases.run(GetParam(), GetParam() == testing::DistancePairKind::kHullMesh ? 3000 : 6000, stats);
  RecordProperty("max_error_nm", static_cast<int>(stats.max_error * 1e9));
  EXPECT_LE(stats.max_overestimate, kGuarantee) << stats.worst;
  EXPECT_LE(stats.max_error, kGuarantee) << stats.worst;
  EXPECT_EQ(stats.uncertified_disputed, 0) << stats.worst;
  // Both outcomes drawn often enough to mean something.
  EXPECT_GT(stats.separated, stats.pairs / 4);
  EXPECT_GT(stats.overlapping_agreed, stats.pairs / 50);
}

INSTANTIATE_TEST_SUITE_P(EveryPairKind, DistanceKernel, ::testing::ValuesIn(testing::kDistancePairKinds),
                         [](const auto& info) {
                           std::string name = testing::distancePairKindName(info.param);
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

TEST(DistanceKernel, BoxFacesExactlyParallel) {
  // FCL #508's shape: two boxes face to face, no rotation; GST_INDEP's answers here were up to 8.6 mm long.
  const fcl::Boxd a(0.1, 0.1, 0.1);
  const fcl::Boxd b(0.6, 0.6, 0.4);
  for (int k = 0; k < 100; ++k) {
    Eigen::Isometry3d X_SA = Eigen::Isometry3d::Identity();
    X_SA.translation() = Eigen::Vector3d(0.01 * k - 0.5, 0.003 * k, 0.05 + 0.2 + 0.001 * k);
    const distance::PairDistanceResult d =
        distance::pairDistance(a, X_SA, X_SA.translation(), 0.087, b, Eigen::Isometry3d::Identity(), 1.0);
    const double dx = std::max(0.0, std::abs(X_SA.translation().x()) - 0.35);
    EXPECT_NEAR(d.distance, std::hypot(dx, 0.001 * k), 1e-9) << k;
  }
}

TEST(DistanceKernel, NonFiniteShapesReportOverlapNotFar) {
  // A NaN placement must never read as "far away": the caller then treats the pair as in contact.
  const fcl::Boxd a(0.1, 0.1, 0.1);
  Eigen::Isometry3d X_SA = Eigen::Isometry3d::Identity();
  X_SA.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const distance::PairDistanceResult d =
      distance::pairDistance(a, X_SA, X_SA.translation(), 0.087, a, Eigen::Isometry3d::Identity(), 1.0);
  EXPECT_TRUE(d.overlapping);
}

}  // namespace
}  // namespace cdik::core
