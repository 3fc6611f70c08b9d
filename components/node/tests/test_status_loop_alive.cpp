// The status thread's report of the loop's health (StatusPublisher::setLoopAliveCallback, which feeds systemd's
// watchdog in cdik_node): called only after statuses whose cycle count grew, never before a loop is attached, and
// not while the attached loop makes no cycle. One participant on real Fast DDS (the Status writer needs one).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "cdik/node/dds_support.hpp"
#include "cdik/node/input_rejections.hpp"
#include "cdik/node/status_publisher.hpp"
#include "cdik_msgs/msg/StatusPubSubTypes.h"
#include "loop_test_support.hpp"

namespace cdik::node {
namespace {

namespace fdds = eprosima::fastdds::dds;
using testing::LoopFixture;
using testing::ur10eBox;

void sleepMs(int ms) {
  std::this_thread::sleep_for(std::chrono::milliseconds(ms));
}

TEST(StatusLoopAlive, OnlyWhileTheAttachedLoopMakesCycles) {
  dds::loadQosFile(std::string(CDIK_SOURCE_DIR) + "/qos/cdik_qos.xml");
  // 177: free of every other test's domains (tests/deploy has 175 and 176).
  fdds::DomainParticipant* participant = dds::createParticipant(177, "cdik_participant_shm", "status_alive_test");
  fdds::Publisher* publisher = dds::createPublisher(participant);
  fdds::TypeSupport status_type{new cdik_msgs::msg::dds_::Status_PubSubType()};
  fdds::DataWriter* writer =
      dds::createWriter(publisher, dds::createRosTopic(participant, "/test/cdik/status", status_type),
                        dds::writerQos(publisher, "cdik_status_writer"), "cdik_status_writer");
  {
    LoopFixture f;
    InputRejections rejections;
    // 200 Hz: a status every 5 ms.
    StatusPublisher status(writer, ur10eBox().model, "world", 200.0, rejections, {}, "");
    std::atomic<int> alive_calls{0};
    status.setLoopAliveCallback([&alive_calls] { alive_calls.fetch_add(1); });
    status.start();
    sleepMs(100);
    EXPECT_EQ(alive_calls.load(), 0) << "no loop attached yet (start-up)";

    status.attachLoop(&f.loop);
    sleepMs(100);
    EXPECT_EQ(alive_calls.load(), 0) << "the attached loop has made no cycle";

    std::int64_t now = monotonicNs();
    const std::int64_t period = f.loop.periodNs();
    for (int cycle = 0; cycle < 25; ++cycle) {  // about 25 statuses, each after a cycle
      f.loop.runCycle(now, CycleTrigger::kTimer, now);
      now += period;
      sleepMs(5);
    }
    sleepMs(20);  // the last cycle's status
    const int while_cycling = alive_calls.load();
    EXPECT_GE(while_cycling, 2) << "the loop made 25 cycles over about 25 statuses (fewer under host load)";
    EXPECT_LE(while_cycling, 26) << "at most once per status whose cycle count grew";

    sleepMs(100);
    EXPECT_EQ(alive_calls.load(), while_cycling) << "the loop stopped cycling: no more reports";
    status.stopAndPublishFinal(0.1);
  }
  dds::deleteParticipant(participant);
}

}  // namespace
}  // namespace cdik::node
