// ros_discovery_info in both graph layouts: the bytes a peer receives (16-byte Gid for Iron and later, 24 for
// Humble), and auto-detection following the first ROS 2 peer's writer (a type hash in its USER_DATA or none).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cstring>
#include <thread>

#include "cdik/ros_dds/entities.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/node_graph.hpp"
#include "cdik/ros_dds/participant.hpp"
#include "cdik/ros_dds/qos.hpp"
#include "cdik/ros_dds/raw_payload.hpp"

namespace cdik::ros_dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

constexpr const char* kInfoType = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
constexpr int kDomain = 3;  // cdik_ros_dds tests: domains 1..8 (the node's process tests start at 10)

fdds::DomainParticipant* makeParticipant(const std::string& name) {
  loadQosFile(std::string(CDIK_SOURCE_DIR) + "/qos/cdik_qos.xml");
  return createParticipant(kDomain, "cdik_participant_udp", name);
}

/// A peer reading (and optionally writing) ros_discovery_info as raw bytes.
struct GraphPeer {
  explicit GraphPeer(const std::string& user_data)
      : participant(makeParticipant("graph_peer")), dds(participant, "peer") {
    reader = dds.createReaderOfType(kDiscoveryInfoTopic, fdds::TypeSupport(new RawPayloadPubSubType(kInfoType, 4096)),
                                    dds.readerQos("ros2_discovery_info_reader"), nullptr, false);
    if (!user_data.empty()) {
      fdds::DataWriterQos qos = dds.writerQos("ros2_discovery_info_writer");
      qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(user_data.begin(), user_data.end()));
      writer = dds.createWriterOfType(kDiscoveryInfoTopic, fdds::TypeSupport(new RawPayloadPubSubType(kInfoType, 4096)),
                                      qos, nullptr, false);
    }
  }
  ~GraphPeer() {
    dds.deleteAll();
    deleteParticipant(participant);
  }

  /// The newest sample of `from` (the announcer's participant), waiting up to 5 s for one of `size` Gid bytes.
  bool awaitSample(const eprosima::fastrtps::rtps::GUID_t& from, std::size_t gid_size, RawPayload& sample) {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
      RawPayload raw;
      fdds::SampleInfo info;
      while (reader->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || info.sample_identity.writer_guid().guidPrefix != from.guidPrefix) continue;
        // 4 encapsulation bytes, the gid, then the node sequence's length (1).
        std::uint32_t count = 0;
        if (raw.bytes.size() < 4 + gid_size + 4) continue;
        std::memcpy(&count, raw.bytes.data() + 4 + gid_size, 4);
        if (count == 1) {
          sample = raw;
          return true;
        }
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  fdds::DomainParticipant* participant;
  DdsEntities dds;
  fdds::DataReader* reader = nullptr;
  fdds::DataWriter* writer = nullptr;
};

void expectGid(const RawPayload& sample, const eprosima::fastrtps::rtps::GUID_t& participant, std::size_t size) {
  const GuidBytes bytes = guidBytes(participant);
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), sample.bytes.begin() + 4));
  for (std::size_t i = 16; i < size; ++i) EXPECT_EQ(sample.bytes[4 + i], 0) << "padding byte " << i;
}

bool awaitLayout(const NodeGraphAnnouncer& announcer, RosDistro layout) {
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (announcer.layout() != layout && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(5ms);
  return announcer.layout() == layout;
}

TEST(NodeGraph, ParsesDistros) {
  EXPECT_EQ(parseRosDistro("auto"), RosDistro::kAuto);
  EXPECT_EQ(parseRosDistro("humble"), RosDistro::kHumble);
  EXPECT_EQ(parseRosDistro("jazzy"), RosDistro::kJazzy);
  EXPECT_EQ(parseRosDistro("iron"), RosDistro::kJazzy);
  EXPECT_THROW(parseRosDistro("foxy"), std::invalid_argument);
}

TEST(NodeGraph, ConfiguredLayoutsOnTheWire) {
  for (RosDistro distro : {RosDistro::kJazzy, RosDistro::kHumble}) {
    fdds::DomainParticipant* node = makeParticipant("cdik");
    {
      GraphPeer peer("");
      NodeGraphAnnouncer announcer(node, "/", "cdik", distro);
      const std::size_t gid_size = distro == RosDistro::kHumble ? 24 : 16;
      RawPayload sample;
      ASSERT_TRUE(peer.awaitSample(node->guid(), gid_size, sample)) << toString(distro);
      expectGid(sample, node->guid(), gid_size);
      EXPECT_EQ(announcer.layout(), distro);
    }
    deleteParticipant(node);
  }
}

TEST(NodeGraph, AutoFollowsAHumblePeer) {
  fdds::DomainParticipant* node = makeParticipant("cdik");
  {
    NodeGraphAnnouncer announcer(node, "/", "cdik", RosDistro::kAuto);
    EXPECT_EQ(announcer.layout(), RosDistro::kJazzy);  // until a ROS 2 peer is seen
    GraphPeer humble("enclave=/;");                    // Humble's writers carry no type hash
    ASSERT_TRUE(awaitLayout(announcer, RosDistro::kHumble));
    RawPayload sample;
    ASSERT_TRUE(humble.awaitSample(node->guid(), 24, sample));
    expectGid(sample, node->guid(), 24);
  }
  deleteParticipant(node);
}

TEST(NodeGraph, AutoKeepsTheIronLayoutForAJazzyPeer) {
  fdds::DomainParticipant* node = makeParticipant("cdik");
  {
    NodeGraphAnnouncer announcer(node, "/", "cdik", RosDistro::kAuto);
    GraphPeer jazzy("typehash=RIHS01_0000000000000000000000000000000000000000000000000000000000000000;");
    RawPayload sample;
    ASSERT_TRUE(jazzy.awaitSample(node->guid(), 16, sample));
    std::this_thread::sleep_for(200ms);  // time for a wrong switch to show
    EXPECT_EQ(announcer.layout(), RosDistro::kJazzy);
  }
  deleteParticipant(node);
}

}  // namespace
}  // namespace cdik::ros_dds
