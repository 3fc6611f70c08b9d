// The node's DDS ends over real Fast DDS (two participants in this process, shared memory): the command writer's
// JointState and Float64MultiArray samples, and the joint-state intake's name matching and checks.
#include <gtest/gtest.h>
#include <unistd.h>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

#include "cdik/node/command_writer.hpp"
#include "cdik/node/dds_support.hpp"
#include "cdik/node/input_intake.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "std_msgs/msg/Float64MultiArrayPubSubTypes.h"

namespace cdik::node {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

/// Two participants on a domain of this process's own; everything they contain is deleted at the end.
class DdsPair : public ::testing::Test {
 protected:
  void SetUp() override {
    dds::loadQosFile(std::string(CDIK_SOURCE_DIR) + "/qos/cdik_qos.xml");
    // 136..159: free of the process tests (10..119), the allocation test (120..129) and the parameter tests (130..135).
    const int domain = 136 + static_cast<int>(getpid() % 24);
    writer_side = dds::createParticipant(domain, "cdik_participant_shm", "endpoint_test_writer");
    reader_side = dds::createParticipant(domain, "cdik_participant_shm", "endpoint_test_reader");
    publisher = dds::createPublisher(writer_side);
    subscriber = dds::createSubscriber(reader_side);
  }
  void TearDown() override {
    dds::deleteParticipant(writer_side);
    dds::deleteParticipant(reader_side);
  }

  static bool waitForMatch(fdds::DataWriter* writer) {
    for (int i = 0; i < 10000; ++i) {
      fdds::PublicationMatchedStatus status;
      writer->get_publication_matched_status(status);
      if (status.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

  template <typename Sample>
  static bool takeWithin(fdds::DataReader* reader, Sample& sample, double seconds) {
    fdds::SampleInfo info;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < deadline) {
      if (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK && info.valid_data) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  }

  fdds::DomainParticipant* writer_side = nullptr;
  fdds::DomainParticipant* reader_side = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  fdds::TypeSupport joint_w{new sensor_msgs::msg::dds_::JointState_PubSubType()};
  fdds::TypeSupport joint_r{new sensor_msgs::msg::dds_::JointState_PubSubType()};
  fdds::TypeSupport array_w{new std_msgs::msg::dds_::Float64MultiArray_PubSubType()};
  fdds::TypeSupport array_r{new std_msgs::msg::dds_::Float64MultiArray_PubSubType()};
};

TEST_F(DdsPair, CommandWriterSendsNamesPositionsVelocitiesAndTheControllerArray) {
  for (const ControllerInterface interface : {ControllerInterface::kPosition, ControllerInterface::kVelocity}) {
    const std::string suffix = interface == ControllerInterface::kPosition ? "p" : "v";
    fdds::DataWriter* joint_writer =
        dds::createWriter(publisher, dds::createRosTopic(writer_side, "/test_" + suffix + "/joint_command", joint_w),
                          dds::writerQos(publisher, "cdik_command_reliable_writer"), "cdik_command_reliable_writer");
    fdds::DataWriter* array_writer =
        dds::createWriter(publisher, dds::createRosTopic(writer_side, "/test_" + suffix + "/commands", array_w),
                          dds::writerQos(publisher, "cdik_controller_writer"), "cdik_controller_writer");
    fdds::DataReader* joint_reader =
        dds::createReader(subscriber, dds::createRosTopic(reader_side, "/test_" + suffix + "/joint_command", joint_r),
                          dds::readerQos(subscriber, "cdik_command_reliable_reader"), "cdik_command_reliable_reader");
    fdds::DataReader* array_reader =
        dds::createReader(subscriber, dds::createRosTopic(reader_side, "/test_" + suffix + "/commands", array_r),
                          dds::readerQos(subscriber, "cdik_command_reliable_reader"), "cdik_command_reliable_reader");
    ASSERT_TRUE(waitForMatch(joint_writer));
    ASSERT_TRUE(waitForMatch(array_writer));

    CommandWriter writer(joint_writer, array_writer, {"a", "b", "c"}, interface);
    core::SceneVector q(3);
    q << 0.1, -0.2, 0.3;
    core::SceneVector qd(3);
    qd << 1.0, 2.0, -3.0;
    const std::int64_t stamp = 1'700'000'000'123'456'789LL;
    ASSERT_TRUE(writer.publishCommand(q, qd, stamp));

    sensor_msgs::msg::dds_::JointState_ command;
    ASSERT_TRUE(takeWithin(joint_reader, command, 5.0));
    EXPECT_EQ(command.name(), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_EQ(command.position(), (std::vector<double>{0.1, -0.2, 0.3}));
    EXPECT_EQ(command.velocity(), (std::vector<double>{1.0, 2.0, -3.0}));
    EXPECT_TRUE(command.effort().empty());
    EXPECT_EQ(command.header().stamp().sec(), 1'700'000'000);
    EXPECT_EQ(command.header().stamp().nanosec(), 123'456'789u);

    std_msgs::msg::dds_::Float64MultiArray_ array;
    ASSERT_TRUE(takeWithin(array_reader, array, 5.0));
    EXPECT_EQ(array.data(), interface == ControllerInterface::kPosition ? command.position() : command.velocity());
    EXPECT_TRUE(array.layout().dim().empty());
  }
}

class CountingReporter final : public RejectionReporter {
 public:
  void reportRejection(const std::string& input, const std::string& reason) override {
    last = input + ": " + reason;
    ++count;
  }
  std::string last;
  int count = 0;
};

TEST_F(DdsPair, JointStateIntakeMatchesNamesAndRefusesBadSamples) {
  fdds::DataWriter* writer =
      dds::createWriter(publisher, dds::createRosTopic(writer_side, "/test/joint_states", joint_w),
                        dds::writerQos(publisher, "cdik_command_reliable_writer"), "cdik_command_reliable_writer");
  SharedLatestValueSlot<JointStateSample> slot;
  CountingReporter rejections;
  JointStateIntake intake("/test/joint_states", {"j1", "j2", "j3"}, slot, rejections);
  dds::createReader(subscriber, dds::createRosTopic(reader_side, "/test/joint_states", joint_r),
                    dds::readerQos(subscriber, "cdik_command_reliable_reader"), "cdik_command_reliable_reader", &intake,
                    fdds::StatusMask::data_available());
  ASSERT_TRUE(waitForMatch(writer));

  auto waitFor = [&](const std::function<bool()>& condition) {
    for (int i = 0; i < 5000 && !condition(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return condition();
  };
  sensor_msgs::msg::dds_::JointState_ state;
  // Two of three joints, plus a gripper joint the scene does not have: not complete yet.
  state.name({"j2", "gripper", "j1"});
  state.position({2.0, 9.0, 1.0});
  state.velocity({0.2, 0.9, 0.1});
  writer->write(&state);
  core::SceneVector q;
  ASSERT_TRUE(waitFor([&] { return slot.hasFresh(); }));
  EXPECT_FALSE(intake.completeState(q));
  // The third joint, from another message: complete, in scene order.
  state.name({"j3"});
  state.position({3.0});
  state.velocity({0.3});
  writer->write(&state);
  ASSERT_TRUE(waitFor([&] { return intake.completeState(q); }));
  EXPECT_EQ(q, (core::SceneVector(3) << 1.0, 2.0, 3.0).finished());
  ASSERT_TRUE(waitFor([&] {
    slot.update();  // keeps the last value taken: the condition stays true once met
    return slot.front().complete;
  }));
  EXPECT_TRUE(slot.front().has_velocity);
  EXPECT_DOUBLE_EQ(slot.front().qd[2], 0.3);

  // Mismatched sizes and non-finite values are refused with a reason.
  state.name({"j1", "j2"});
  state.position({1.0});
  state.velocity({});
  writer->write(&state);
  ASSERT_TRUE(waitFor([&] { return rejections.count >= 1; }));
  EXPECT_NE(rejections.last.find("sizes differ"), std::string::npos) << rejections.last;
  state.name({"j1"});
  state.position({std::nan("")});
  writer->write(&state);
  ASSERT_TRUE(waitFor([&] { return rejections.count >= 2; }));
  EXPECT_NE(rejections.last.find("not finite"), std::string::npos) << rejections.last;
  EXPECT_TRUE(intake.completeState(q));
  EXPECT_DOUBLE_EQ(q[0], 1.0);  // the refused sample changed nothing
}

}  // namespace
}  // namespace cdik::node
