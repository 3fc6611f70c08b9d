// qos/cdik_qos.xml as Fast DDS itself reads it: every profile the node and the tools use exists with the QoS
// its README states, durations are what they claim (a fractional <sec> would silently be 0), and the
// participant profiles build their transports.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <utility>
#include <vector>

#include "cdik/node/dds_support.hpp"
#include "cdik/node/node_config.hpp"

namespace cdik::node {
namespace {

using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;
namespace rtps = eprosima::fastrtps;

class QosProfiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { dds::loadQosFile(std::string(CDIK_SOURCE_DIR) + "/qos/cdik_qos.xml"); }

  static rtps::PublisherAttributes writer(const std::string& name) {
    rtps::PublisherAttributes attributes;
    EXPECT_EQ(XMLProfileManager::fillPublisherAttributes(name, attributes, false), XMLP_ret::XML_OK) << name;
    return attributes;
  }
  static rtps::SubscriberAttributes reader(const std::string& name) {
    rtps::SubscriberAttributes attributes;
    EXPECT_EQ(XMLProfileManager::fillSubscriberAttributes(name, attributes, false), XMLP_ret::XML_OK) << name;
    return attributes;
  }
};

constexpr double kDeadline = 0.012;  // 8 ms loop period + 4 ms allowance

TEST_F(QosProfiles, PeriodicStreamsAreKeepLastOneWithTheDerivedDeadline) {
  for (const char* name : {"cdik_pose_writer", "cdik_pose_reliable_writer", "cdik_command_writer",
                           "cdik_command_reliable_writer", "cdik_controller_writer"}) {
    const auto attributes = writer(name);
    EXPECT_EQ(attributes.topic.historyQos.kind, eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS) << name;
    EXPECT_EQ(attributes.topic.historyQos.depth, 1) << name;
    EXPECT_EQ(attributes.qos.m_deadline.period.seconds, 0) << name;
    EXPECT_EQ(attributes.qos.m_deadline.period.nanosec, 12'000'000u) << name;
    EXPECT_EQ(attributes.qos.m_durability.kind, eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS) << name;
  }
  for (const char* name :
       {"cdik_pose_reader", "cdik_pose_reliable_reader", "cdik_command_reader", "cdik_command_reliable_reader"}) {
    const auto attributes = reader(name);
    EXPECT_EQ(attributes.topic.historyQos.depth, 1) << name;
    EXPECT_DOUBLE_EQ(dds::toSeconds(attributes.qos.m_deadline.period), kDeadline) << name;
  }
  EXPECT_DOUBLE_EQ(dds::derivedDeadline(1.0 / 125.0, defaultNodeConfig().qos.deadline_allowance), kDeadline);
}

TEST_F(QosProfiles, ReliabilityAsDocumented) {
  using eprosima::fastdds::dds::BEST_EFFORT_RELIABILITY_QOS;
  using eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  EXPECT_EQ(writer("cdik_pose_writer").qos.m_reliability.kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(reader("cdik_pose_reader").qos.m_reliability.kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer("cdik_pose_reliable_writer").qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer("cdik_command_writer").qos.m_reliability.kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(writer("cdik_command_reliable_writer").qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer("cdik_controller_writer").qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer("cdik_status_writer").qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader("cdik_status_reader").qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader("cdik_joint_states_reader").qos.m_reliability.kind, BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(dds::toSeconds(reader("cdik_pose_reader_no_deadline").qos.m_deadline.period),
            dds::toSeconds(rtps::c_TimeInfinite));
}

TEST_F(QosProfiles, ObstacleMapsAreReliableTransientLocalKeepLastOne) {
  for (const char* name : {"cdik_obstacle_reader"}) {
    const auto attributes = reader(name);
    EXPECT_EQ(attributes.qos.m_reliability.kind, eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(attributes.qos.m_durability.kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
    EXPECT_EQ(attributes.topic.historyQos.depth, 1);
  }
  const auto map_writer = writer("cdik_obstacle_writer");
  EXPECT_EQ(map_writer.qos.m_durability.kind, eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(reader("cdik_obstacle_reader_volatile").qos.m_durability.kind,
            eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS);
}

TEST_F(QosProfiles, VisualTopicsAsRos2sOwnPublishersOfThem) {
  using eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
  using eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  using eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  // robot_state_publisher's /robot_description and tf2's static broadcaster: latched, depth 1.
  for (const char* name : {"cdik_robot_description_writer", "cdik_tf_static_writer"}) {
    const auto attributes = writer(name);
    EXPECT_EQ(attributes.qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS) << name;
    EXPECT_EQ(attributes.qos.m_durability.kind, TRANSIENT_LOCAL_DURABILITY_QOS) << name;
    EXPECT_EQ(attributes.topic.historyQos.depth, 1) << name;
  }
  // tf2's dynamic broadcaster (depth 100) and a marker publisher (rclcpp's default depth 10): volatile.
  for (const auto& [name, depth] :
       std::vector<std::pair<const char*, int>>{{"cdik_tf_writer", 100}, {"cdik_markers_writer", 10}}) {
    const auto attributes = writer(name);
    EXPECT_EQ(attributes.qos.m_reliability.kind, RELIABLE_RELIABILITY_QOS) << name;
    EXPECT_EQ(attributes.qos.m_durability.kind, VOLATILE_DURABILITY_QOS) << name;
    EXPECT_EQ(attributes.topic.historyQos.depth, depth) << name;
  }
}

TEST_F(QosProfiles, ParticipantProfilesBuildTheirTransports) {
  const int domain = 200 + static_cast<int>(getpid() % 30);
  // The default has no shared memory: Fast DDS 2.9.1's SHM transport aborts when a 2.14 peer shares /dev/shm.
  const std::vector<std::pair<const char*, std::vector<std::string>>> expected = {
      {"cdik_participant", {"UDPv4"}},
      {"cdik_participant_udp", {"UDPv4"}},
      {"cdik_participant_shm", {"SHM"}},
      {"cdik_participant_shm_udp", {"SHM", "UDPv4"}}};
  for (const auto& [profile, kinds] : expected) {
    auto* participant = dds::createParticipant(domain, profile, "cdik_qos_test");
    ASSERT_NE(participant, nullptr) << profile;
    eprosima::fastdds::dds::DomainParticipantQos qos;
    participant->get_qos(qos);
    EXPECT_FALSE(qos.transport().use_builtin_transports) << profile;
    std::vector<std::string> built;
    for (const auto& descriptor : qos.transport().user_transports) {
      if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(descriptor.get())) {
        built.emplace_back("SHM");
      } else if (dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(descriptor.get())) {
        built.emplace_back("UDPv4");
      } else {
        built.emplace_back("other");
      }
    }
    EXPECT_EQ(built, kinds) << profile;
    dds::deleteParticipant(participant);
  }
  EXPECT_THROW(dds::createParticipant(domain, "no_such_profile", "x"), std::runtime_error);
}

}  // namespace
}  // namespace cdik::node
