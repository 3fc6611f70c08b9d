// Every rejection path of an operator pose, and the frames a pose may be given in.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cdik/core/scene_builder.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/node/pose_ownership.hpp"
#include "cdik/node/pose_validation.hpp"

namespace cdik::node {
namespace {

struct Bimanual {
  core::SceneFile scene = core::loadSceneFile("bimanual_ur5");
  core::SceneModel model = core::buildScene(scene.spec);
};

const Bimanual& bimanual() {
  static const Bimanual instance;
  return instance;
}

PoseInput poseAt(const std::string& frame, std::int64_t stamp_ns) {
  PoseInput pose;
  pose.frame_id = frame;
  pose.stamp_ns = stamp_ns;
  pose.position[0] = 0.4;
  pose.position[1] = 0.1;
  pose.position[2] = 0.2;
  // 90 degrees about z.
  pose.orientation_xyzw[2] = std::sqrt(0.5);
  pose.orientation_xyzw[3] = std::sqrt(0.5);
  return pose;
}

class PoseValidationTest : public ::testing::Test {
 protected:
  PoseValidator right{bimanual().scene, bimanual().model, 1, PoseCheckLimits{1e-3, 0.1}};
  std::int64_t now = 1'700'000'000LL * kNanosPerSecond;
  Eigen::Isometry3d X_ST;
  PoseRejection kind = PoseRejection::kNone;
  std::string reason;
};

TEST_F(PoseValidationTest, SceneFrameAndEmptyFrameAreTheSceneFrame) {
  for (const std::string frame : {"world", ""}) {
    ASSERT_TRUE(right.check(poseAt(frame, now), now, X_ST, kind, reason)) << reason;
    EXPECT_TRUE(X_ST.translation().isApprox(Eigen::Vector3d(0.4, 0.1, 0.2)));
    EXPECT_TRUE(X_ST.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix()));
  }
}

TEST_F(PoseValidationTest, BaseLinkFramesApplyTheBasePose) {
  // The right UR5 stands at y = -0.35 in the scene.
  ASSERT_TRUE(right.check(poseAt("base_link", now), now, X_ST, kind, reason)) << reason;
  EXPECT_TRUE(X_ST.translation().isApprox(Eigen::Vector3d(0.4, 0.1 - 0.35, 0.2)));
  ASSERT_TRUE(right.check(poseAt("left/base_link", now), now, X_ST, kind, reason)) << reason;
  EXPECT_TRUE(X_ST.translation().isApprox(Eigen::Vector3d(0.4, 0.1 + 0.35, 0.2)));
}

TEST_F(PoseValidationTest, RejectsNotFinite) {
  PoseInput pose = poseAt("world", now);
  pose.position[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(right.check(pose, now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kNotFinite);
  EXPECT_NE(reason.find("not finite"), std::string::npos) << reason;
  pose = poseAt("world", now);
  pose.orientation_xyzw[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(right.check(pose, now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kNotFinite);
}

TEST_F(PoseValidationTest, RejectsNonUnitQuaternionBeyondTheTolerance) {
  PoseInput pose = poseAt("world", now);
  pose.orientation_xyzw[3] += 0.01;  // |q| off 1 by about 7e-3
  EXPECT_FALSE(right.check(pose, now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kNonUnitQuaternion);
  EXPECT_NE(reason.find("norm"), std::string::npos) << reason;
  // Within the tolerance: accepted and renormalised.
  pose = poseAt("world", now);
  pose.orientation_xyzw[3] *= 1.0005;
  pose.orientation_xyzw[2] *= 1.0005;
  ASSERT_TRUE(right.check(pose, now, X_ST, kind, reason)) << reason;
  EXPECT_NEAR((X_ST.linear().transpose() * X_ST.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST_F(PoseValidationTest, RejectsUnknownFramesListingTheAcceptedOnes) {
  EXPECT_FALSE(right.check(poseAt("odom", now), now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kUnknownFrame);
  EXPECT_NE(reason.find("'odom'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("'world'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("right/base_link"), std::string::npos) << reason;
}

TEST_F(PoseValidationTest, RejectsStaleAndFutureStamps) {
  EXPECT_FALSE(right.check(poseAt("world", now - secondsToNs(0.5)), now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kStale);
  EXPECT_NE(reason.find("0.500 s old"), std::string::npos) << reason;
  EXPECT_FALSE(right.check(poseAt("world", now + secondsToNs(0.5)), now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kFuture);
  // A zero stamp (unset) is as stale as it gets.
  EXPECT_FALSE(right.check(poseAt("world", 0), now, X_ST, kind, reason));
  EXPECT_EQ(kind, PoseRejection::kStale);
  EXPECT_TRUE(right.check(poseAt("world", now - secondsToNs(0.05)), now, X_ST, kind, reason)) << reason;
}

TEST_F(PoseValidationTest, AZeroMaxAgeSwitchesTheStampCheckOff) {
  const PoseValidator any_age(bimanual().scene, bimanual().model, 0, PoseCheckLimits{1e-3, 0.0});
  EXPECT_TRUE(any_age.check(poseAt("world", 0), now, X_ST, kind, reason)) << reason;
}

eprosima::fastrtps::rtps::GUID_t writerGuid(std::uint8_t id) {
  eprosima::fastrtps::rtps::GUID_t guid;
  guid.guidPrefix.value[0] = id;
  guid.entityId.value[3] = 0x03;
  return guid;
}

TEST(PoseOwnership, TheDrivingPublisherKeepsTheChainUntilItFallsSilent) {
  PoseOwnership ownership(0.25);
  const std::int64_t t0 = secondsToNs(100.0);
  std::string reason;
  EXPECT_TRUE(ownership.admit(writerGuid(1), t0, reason));
  // A second publisher while the first streams: refused, naming both and the handover time.
  EXPECT_FALSE(ownership.admit(writerGuid(2), t0 + secondsToNs(0.004), reason));
  EXPECT_NE(reason.find("while 01"), std::string::npos) << reason;
  EXPECT_NE(reason.find("after 0.250 s"), std::string::npos) << reason;
  EXPECT_TRUE(ownership.admit(writerGuid(1), t0 + secondsToNs(0.008), reason));
  // The first one's gaps shorter than the handover keep it the owner.
  EXPECT_FALSE(ownership.admit(writerGuid(2), t0 + secondsToNs(0.2), reason));
  // Silent longer than the handover: the next publisher to send takes over, and the first is now the second.
  EXPECT_TRUE(ownership.admit(writerGuid(2), t0 + secondsToNs(0.3), reason));
  EXPECT_FALSE(ownership.admit(writerGuid(1), t0 + secondsToNs(0.31), reason));
}

TEST(PoseOwnership, AZeroHandoverTakesEveryPublisher) {
  PoseOwnership ownership(0.0);
  std::string reason;
  EXPECT_TRUE(ownership.admit(writerGuid(1), 1000, reason));
  EXPECT_TRUE(ownership.admit(writerGuid(2), 1001, reason));
  EXPECT_TRUE(ownership.admit(writerGuid(1), 1002, reason));
}

}  // namespace
}  // namespace cdik::node
