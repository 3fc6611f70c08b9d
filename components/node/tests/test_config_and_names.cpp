// The runtime-parameter seam (ConfigMailbox), joint naming, and the DDS helpers that need no participant.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/node/config_mailbox.hpp"
#include "cdik/node/dds_support.hpp"
#include "cdik/node/joint_naming.hpp"

namespace cdik::node {
namespace {

TEST(ConfigMailbox, AcceptedConfigIsAdoptedOnceAtTheNextCycle) {
  core::ControllerConfig initial;
  ConfigMailbox mailbox(initial);
  core::ControllerConfig in_loop = initial;
  EXPECT_FALSE(mailbox.adopt(in_loop));
  core::ControllerConfig next = initial;
  next.clearance = 0.02;
  EXPECT_EQ(mailbox.request(next), "");
  EXPECT_DOUBLE_EQ(mailbox.accepted().clearance, 0.02);
  EXPECT_TRUE(mailbox.adopt(in_loop));
  EXPECT_DOUBLE_EQ(in_loop.clearance, 0.02);
  EXPECT_FALSE(mailbox.adopt(in_loop));
}

TEST(ConfigMailbox, StampsEachChangeWithItsReceiptAndTheCycleUnderWay) {
  ConfigMailbox mailbox(core::ControllerConfig{});
  core::ControllerConfig in_loop;
  ConfigChangeStamp stamp;
  EXPECT_FALSE(mailbox.adopt(in_loop, 7, stamp));  // the loop announces cycle 7; nothing new yet
  core::ControllerConfig next;
  next.clearance = 0.03;
  ASSERT_EQ(mailbox.request(next), "");
  EXPECT_EQ(mailbox.acceptedStamp().change, 1u);
  EXPECT_EQ(mailbox.acceptedStamp().received_cycle, 7u);
  EXPECT_GT(mailbox.acceptedStamp().received_ns, 0);
  ASSERT_TRUE(mailbox.adopt(in_loop, 8, stamp));
  EXPECT_DOUBLE_EQ(in_loop.clearance, 0.03);
  EXPECT_EQ(stamp.change, 1u);
  EXPECT_EQ(stamp.received_cycle, 7u);
  // Two changes before the next cycle: the latest wins (its number says how many were accepted).
  next.clearance = 0.02;
  ASSERT_EQ(mailbox.request(next), "");
  next.clearance = 0.015;
  ASSERT_EQ(mailbox.request(next), "");
  ASSERT_TRUE(mailbox.adopt(in_loop, 9, stamp));
  EXPECT_DOUBLE_EQ(in_loop.clearance, 0.015);
  EXPECT_EQ(stamp.change, 3u);
  EXPECT_EQ(stamp.received_cycle, 8u);
}

TEST(ConfigMailbox, StampsStayConsistentUnderConcurrency) {
  // A requester thread against a loop thread announcing cycles: every adopted change was received during
  // the cycle under way or an earlier one, numbers only grow, and the last change is never lost. (How many
  // cycles after its receipt depends on the scheduling; the process tests measure it in the real node.)
  ConfigMailbox mailbox(core::ControllerConfig{});
  std::atomic<bool> done{false};
  bool consistent = true;
  std::uint64_t last_change = 0;
  std::thread loop([&] {
    core::ControllerConfig config;
    ConfigChangeStamp stamp;
    for (std::uint64_t cycle = 1;; ++cycle) {
      const bool finished = done.load();
      if (mailbox.adopt(config, cycle, stamp)) {
        consistent = consistent && stamp.received_cycle <= cycle && stamp.change > last_change;
        last_change = stamp.change;
      } else if (finished) {
        break;
      }
    }
  });
  for (int i = 0; i < 20000; ++i) {
    core::ControllerConfig next;
    next.clearance = 0.001 * (1 + i % 100);
    ASSERT_EQ(mailbox.request(next), "");
  }
  done = true;
  loop.join();
  EXPECT_TRUE(consistent);
  EXPECT_EQ(last_change, 20000u);
}

TEST(ConfigMailbox, RefusesAHoldTimeoutShorterThanOnePeriod) {
  ConfigMailbox mailbox(core::ControllerConfig{});
  core::ControllerConfig next;
  next.hold_timeout = 0.005;  // the loop period is 8 ms
  const std::string why = mailbox.request(next);
  EXPECT_NE(why.find("hold_timeout"), std::string::npos) << why;
  EXPECT_NE(why.find("loop period"), std::string::npos) << why;
  EXPECT_EQ(mailbox.acceptedStamp().change, 0u);
}

TEST(ConfigMailbox, RefusesOutOfRangeValuesNamingTheField) {
  ConfigMailbox mailbox(core::ControllerConfig{});
  core::ControllerConfig next;
  next.horizon = -1.0;
  const std::string why = mailbox.request(next);
  EXPECT_NE(why.find("horizon"), std::string::npos) << why;
  core::ControllerConfig in_loop;
  EXPECT_FALSE(mailbox.adopt(in_loop));
}

TEST(ConfigMailbox, RefusesChangesOfReadOnlyFields) {
  ConfigMailbox mailbox(core::ControllerConfig{});
  core::ControllerConfig next;
  next.loop_rate = 250.0;
  const std::string why = mailbox.request(next);
  EXPECT_NE(why.find("loop_rate"), std::string::npos) << why;
  EXPECT_NE(why.find("read-only"), std::string::npos) << why;
}

TEST(ConfigMailbox, ManyRequestersOneLoop) {
  ConfigMailbox mailbox(core::ControllerConfig{});
  std::vector<std::thread> requesters;
  for (int t = 0; t < 4; ++t) {
    requesters.emplace_back([&mailbox, t] {
      for (int i = 0; i < 2000; ++i) {
        core::ControllerConfig next;
        next.clearance = 0.001 * (1 + (t * 2000 + i) % 100);
        next.self_clearance = next.clearance;  // the pair must agree in every adopted config
        EXPECT_EQ(mailbox.request(next), "");
      }
    });
  }
  core::ControllerConfig in_loop;
  int adopted = 0;
  for (int i = 0; i < 200000; ++i) {
    if (mailbox.adopt(in_loop)) {
      ++adopted;
      ASSERT_DOUBLE_EQ(in_loop.clearance, in_loop.self_clearance);
    }
  }
  for (auto& thread : requesters) thread.join();
  EXPECT_TRUE(mailbox.adopt(in_loop) || adopted > 0);
}

TEST(JointNaming, OneRobotUsesTheUrdfNames) {
  const core::SceneModel model = core::buildScene(core::loadSceneFile("ur10e_box").spec);
  const auto names = sceneJointNames(model, JointNamePrefix::kAuto);
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(names.front(), "shoulder_pan_joint");
  EXPECT_EQ(names.back(), "wrist_3_joint");
  EXPECT_EQ(sceneJointNames(model, JointNamePrefix::kChain).front(), "arm_shoulder_pan_joint");
}

TEST(JointNaming, TwoRobotsGetUniqueTfPrefixStyleNames) {
  const core::SceneModel model = core::buildScene(core::loadSceneFile("bimanual_ur5").spec);
  const auto names = sceneJointNames(model, JointNamePrefix::kAuto);
  ASSERT_EQ(names.size(), 12u);
  EXPECT_EQ(names[0], "left_shoulder_pan_joint");
  EXPECT_EQ(names[6], "right_shoulder_pan_joint");
  EXPECT_THROW(sceneJointNames(model, JointNamePrefix::kNone), std::invalid_argument);
}

TEST(DdsSupport, RosTopicsGetTheRtPrefix) {
  EXPECT_EQ(dds::ddsTopicName("/cdik/joint_command"), "rt/cdik/joint_command");
  EXPECT_THROW(dds::ddsTopicName("cdik/status"), std::invalid_argument);
}

TEST(DdsSupport, DurationsHaveIntegerSecondsAndNanosecondsBelowOneSecond) {
  const auto twelve_ms = dds::toDuration(0.012);
  EXPECT_EQ(twelve_ms.seconds, 0);
  EXPECT_EQ(twelve_ms.nanosec, 12'000'000u);
  const auto almost_two = dds::toDuration(1.9999999999);
  EXPECT_EQ(almost_two.seconds, 2);
  EXPECT_EQ(almost_two.nanosec, 0u);
  EXPECT_DOUBLE_EQ(dds::toSeconds(dds::toDuration(2.5)), 2.5);
  EXPECT_DOUBLE_EQ(dds::derivedDeadline(0.008, 0.004), 0.012);
}

}  // namespace
}  // namespace cdik::node
