// Byte-exact XCDR1 checks: what the generated PubSubTypes write must equal bytes laid out here by hand
// from the plain-CDR rules, since that is what rmw_fastrtps and rmw_cyclonedds put on the wire.
//
// The rules used below (little endian):
// - a 4-byte encapsulation header 00 01 00 00 (CDR_LE, options 0) comes first; alignment is counted
//   from the first byte after it;
// - each primitive is aligned to its own size (padding is written as zero here: the test zeroes the
//   buffer, fastcdr skips padding without writing it);
// - a string is a uint32 length that counts the terminating NUL, the bytes, then the NUL;
// - a sequence is a uint32 element count, then the elements; an empty sequence adds no padding;
// - a fixed array (the Gid) is its elements only, with no count.
// The offsets in the comments are relative to the first byte after the encapsulation header.
#include <gtest/gtest.h>

#include <cstdint>
#include <iomanip>
#include <sstream>
#include <vector>

#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "pubsub_test_util.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

using cdik::msgs::testing::DeserializeWithPubSubType;
using cdik::msgs::testing::SerializeWithPubSubType;

// Equal byte vectors, or a failure naming the first offset (after the header) where they part.
::testing::AssertionResult SameBytes(const std::vector<uint8_t>& actual, const std::vector<uint8_t>& expected) {
  if (actual == expected) {
    return ::testing::AssertionSuccess();
  }
  size_t first_difference = 0;
  while (first_difference < actual.size() && first_difference < expected.size() &&
         actual[first_difference] == expected[first_difference]) {
    ++first_difference;
  }
  std::ostringstream message;
  message << "sizes " << actual.size() << " (actual) and " << expected.size() << " (expected); first difference at"
          << " payload byte " << first_difference << " (data offset " << static_cast<long>(first_difference) - 4 << ")"
          << std::hex << std::setfill('0');
  if (first_difference < actual.size()) {
    message << ", actual 0x" << std::setw(2) << static_cast<int>(actual[first_difference]);
  }
  if (first_difference < expected.size()) {
    message << ", expected 0x" << std::setw(2) << static_cast<int>(expected[first_difference]);
  }
  return ::testing::AssertionFailure() << message.str();
}

// Values whose IEEE-754 encodings are easy to write by hand; all distinct so a swapped field shows.
//   1.0 = 0x3FF0000000000000    2.0 = 0x4000000000000000   -0.5 = 0xBFE0000000000000
//  0.25 = 0x3FD0000000000000   -1.5 = 0xBFF8000000000000    0.5 = 0x3FE0000000000000
//  -2.0 = 0xC000000000000000
// Stamp: sec 1700000000 = 0x6553F100, nanosec 123456789 = 0x075BCD15.
constexpr int32_t kStampSec = 1'700'000'000;
constexpr uint32_t kStampNanosec = 123'456'789;

TEST(WireBytes, PoseStampedMatchesHandBuiltXcdr1) {
  geometry_msgs::msg::dds_::PoseStamped_ pose;
  pose.header().stamp().sec(kStampSec);
  pose.header().stamp().nanosec(kStampNanosec);
  pose.header().frame_id("base");
  pose.pose().position().x(1.0);
  pose.pose().position().y(2.0);
  pose.pose().position().z(-0.5);
  // Not a unit quaternion: distinct values make a field-order mistake visible.
  pose.pose().orientation().x(0.25);
  pose.pose().orientation().y(-1.5);
  pose.pose().orientation().z(0.5);
  pose.pose().orientation().w(-2.0);

  const std::vector<uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR_LE, options 0
      0x00, 0xF1, 0x53, 0x65,                          //  0: header.stamp.sec = 1700000000
      0x15, 0xCD, 0x5B, 0x07,                          //  4: header.stamp.nanosec = 123456789
      0x05, 0x00, 0x00, 0x00,                          //  8: header.frame_id length 5 ("base" + NUL)
      0x62, 0x61, 0x73, 0x65, 0x00,                    // 12: 'b' 'a' 's' 'e' NUL
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,        // 17: padding to 24 for the first double
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // 24: pose.position.x = 1.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40,  // 32: pose.position.y = 2.0
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // 40: pose.position.z = -0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // 48: pose.orientation.x = 0.25
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0xBF,  // 56: pose.orientation.y = -1.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0x3F,  // 64: pose.orientation.z = 0.5
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0,  // 72: pose.orientation.w = -2.0
  };                                                   // 80: end
  ASSERT_EQ(expected.size(), 4u + 80u);                // guards the literal itself

  EXPECT_TRUE(SameBytes(SerializeWithPubSubType<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(pose), expected));

  // And the other way: bytes laid out by the rules, as another vendor writes them, decode to the sample.
  geometry_msgs::msg::dds_::PoseStamped_ decoded;
  ASSERT_TRUE(DeserializeWithPubSubType<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(expected, &decoded));
  EXPECT_TRUE(decoded == pose);
}

TEST(WireBytes, JointStateMatchesHandBuiltXcdr1) {
  sensor_msgs::msg::dds_::JointState_ joints;
  joints.header().stamp().sec(kStampSec);
  joints.header().stamp().nanosec(kStampNanosec);
  joints.header().frame_id("base");
  joints.name({"j1", "elbow"});
  joints.position({1.0, -0.5});
  joints.velocity({0.25});
  // effort left empty

  const std::vector<uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR_LE, options 0
      0x00, 0xF1, 0x53, 0x65,                          //  0: header.stamp.sec = 1700000000
      0x15, 0xCD, 0x5B, 0x07,                          //  4: header.stamp.nanosec = 123456789
      0x05, 0x00, 0x00, 0x00,                          //  8: header.frame_id length 5
      0x62, 0x61, 0x73, 0x65, 0x00,                    // 12: 'b' 'a' 's' 'e' NUL
      0x00, 0x00, 0x00,                                // 17: padding to 20 for the uint32 count
      0x02, 0x00, 0x00, 0x00,                          // 20: name: 2 strings
      0x03, 0x00, 0x00, 0x00,                          // 24: name[0] length 3
      0x6A, 0x31, 0x00,                                // 28: 'j' '1' NUL
      0x00,                                            // 31: padding to 32
      0x06, 0x00, 0x00, 0x00,                          // 32: name[1] length 6
      0x65, 0x6C, 0x62, 0x6F, 0x77, 0x00,              // 36: 'e' 'l' 'b' 'o' 'w' NUL
      0x00, 0x00,                                      // 42: padding to 44
      0x02, 0x00, 0x00, 0x00,                          // 44: position: 2 doubles
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF0, 0x3F,  // 48: position[0] = 1.0 (48 is 8-aligned: no pad)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xE0, 0xBF,  // 56: position[1] = -0.5
      0x01, 0x00, 0x00, 0x00,                          // 64: velocity: 1 double
      0x00, 0x00, 0x00, 0x00,                          // 68: padding to 72
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F,  // 72: velocity[0] = 0.25
      0x00, 0x00, 0x00, 0x00,                          // 80: effort: 0 doubles, and no padding after
  };                                                   // 84: end
  ASSERT_EQ(expected.size(), 4u + 84u);

  EXPECT_TRUE(SameBytes(SerializeWithPubSubType<sensor_msgs::msg::dds_::JointState_PubSubType>(joints), expected));

  sensor_msgs::msg::dds_::JointState_ decoded;
  ASSERT_TRUE(DeserializeWithPubSubType<sensor_msgs::msg::dds_::JointState_PubSubType>(expected, &decoded));
  EXPECT_TRUE(decoded == joints);
}

rmw_dds_common::msg::dds_::Gid_ GidCountingFrom(uint8_t first_byte) {
  rmw_dds_common::msg::dds_::Gid_ gid;
  for (size_t i = 0; i < gid.data().size(); ++i) {
    gid.data()[i] = static_cast<uint8_t>(first_byte + i);
  }
  return gid;
}

TEST(WireBytes, GidIsSixteenBytesWithNoLengthPrefix) {
  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ info;
  info.gid(GidCountingFrom(0x01));
  EXPECT_EQ(info.gid().data().size(), 16u);

  const std::vector<uint8_t> bytes =
      SerializeWithPubSubType<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(info);
  // header 4 + gid 16 + empty node sequence count 4
  ASSERT_EQ(bytes.size(), 24u);
  for (size_t i = 0; i < 16; ++i) {
    EXPECT_EQ(bytes[4 + i], 0x01 + i) << "gid byte " << i;
  }
  EXPECT_EQ(bytes[20], 0x00);  // node_entities_info_seq count 0 follows the gid directly
}

TEST(WireBytes, ParticipantEntitiesInfoMatchesHandBuiltXcdr1) {
  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ info;
  info.gid(GidCountingFrom(0x01));
  rmw_dds_common::msg::dds_::NodeEntitiesInfo_ node;
  node.node_namespace("/");
  node.node_name("cdik");
  node.reader_gid_seq({GidCountingFrom(0x20)});
  node.writer_gid_seq({GidCountingFrom(0x40)});
  info.node_entities_info_seq({node});

  const std::vector<uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR_LE, options 0
      0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07, 0x08,  //  0: gid.data[0..7]
      0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F, 0x10,  //  8: gid.data[8..15]
      0x01, 0x00, 0x00, 0x00,                          // 16: node_entities_info_seq: 1 node
      0x02, 0x00, 0x00, 0x00,                          // 20: node_namespace length 2
      0x2F, 0x00,                                      // 24: '/' NUL
      0x00, 0x00,                                      // 26: padding to 28
      0x05, 0x00, 0x00, 0x00,                          // 28: node_name length 5
      0x63, 0x64, 0x69, 0x6B, 0x00,                    // 32: 'c' 'd' 'i' 'k' NUL
      0x00, 0x00, 0x00,                                // 37: padding to 40
      0x01, 0x00, 0x00, 0x00,                          // 40: reader_gid_seq: 1 gid
      0x20, 0x21, 0x22, 0x23, 0x24, 0x25, 0x26, 0x27,  // 44: reader_gid_seq[0].data[0..7]
      0x28, 0x29, 0x2A, 0x2B, 0x2C, 0x2D, 0x2E, 0x2F,  // 52: reader_gid_seq[0].data[8..15]
      0x01, 0x00, 0x00, 0x00,                          // 60: writer_gid_seq: 1 gid
      0x40, 0x41, 0x42, 0x43, 0x44, 0x45, 0x46, 0x47,  // 64: writer_gid_seq[0].data[0..7]
      0x48, 0x49, 0x4A, 0x4B, 0x4C, 0x4D, 0x4E, 0x4F,  // 72: writer_gid_seq[0].data[8..15]
  };                                                   // 80: end
  ASSERT_EQ(expected.size(), 4u + 80u);

  EXPECT_TRUE(SameBytes(SerializeWithPubSubType<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(info),
                        expected));

  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ decoded;
  ASSERT_TRUE(
      DeserializeWithPubSubType<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(expected, &decoded));
  EXPECT_TRUE(decoded == info);
}

}  // namespace
