// The service payload layouts of the two ROS 2 RMWs: rmw_fastrtps's plain CDR equals what the generated type
// writes; rmw_cyclonedds's puts {guid, sequence} between the encapsulation and the message.
#include <gtest/gtest.h>

#include <cstring>

#include "cdik/ros_dds/raw_payload.hpp"
#include "rcl_interfaces/srv/GetParametersPubSubTypes.h"

namespace cdik::ros_dds {
namespace {

using Request = rcl_interfaces::srv::dds_::GetParameters_Request_;

Request exampleRequest() {
  Request request;
  request.names({"clearance", "gain"});
  return request;
}

RawPayload generatedBytes(Request request) {
  rcl_interfaces::srv::dds_::GetParameters_Request_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&request, &payload));
  RawPayload raw;
  raw.bytes.assign(payload.data, payload.data + payload.length);
  return raw;
}

TEST(RawPayload, PlainLayoutIsTheGeneratedTypes) {
  const RawPayload encoded = encodeCdr(exampleRequest(), nullptr);
  EXPECT_EQ(encoded.bytes, generatedBytes(exampleRequest()).bytes);
  Request decoded;
  ASSERT_TRUE(decodeCdr(encoded, decoded, nullptr));
  EXPECT_EQ(decoded.names(), exampleRequest().names());
}

TEST(RawPayload, CycloneLayoutCarriesTheHeaderAfterTheEncapsulation) {
  const CycloneRequestHeader header{0x1122334455667788ull, 42};
  const RawPayload encoded = encodeCdr(exampleRequest(), &header);
  const RawPayload plain = generatedBytes(exampleRequest());
  ASSERT_EQ(encoded.bytes.size(), plain.bytes.size() + 16);
  // Encapsulation, then guid and sequence (little-endian), then the plain message bytes unchanged (16 keeps the
  // 8-byte alignment of what follows).
  EXPECT_TRUE(std::equal(plain.bytes.begin(), plain.bytes.begin() + 4, encoded.bytes.begin()));
  std::uint64_t guid = 0;
  std::int64_t sequence = 0;
  std::memcpy(&guid, encoded.bytes.data() + 4, 8);
  std::memcpy(&sequence, encoded.bytes.data() + 12, 8);
  EXPECT_EQ(guid, header.guid);
  EXPECT_EQ(sequence, 42);
  EXPECT_TRUE(std::equal(plain.bytes.begin() + 4, plain.bytes.end(), encoded.bytes.begin() + 20));

  CycloneRequestHeader read;
  Request decoded;
  ASSERT_TRUE(decodeCdr(encoded, decoded, &read));
  EXPECT_EQ(read.guid, header.guid);
  EXPECT_EQ(read.sequence, header.sequence);
  EXPECT_EQ(decoded.names(), exampleRequest().names());
}

TEST(RawPayload, TruncatedBytesDoNotDecode) {
  RawPayload encoded = encodeCdr(exampleRequest(), nullptr);
  encoded.bytes.resize(encoded.bytes.size() - 6);
  Request decoded;
  EXPECT_FALSE(decodeCdr(encoded, decoded, nullptr));
  EXPECT_FALSE(decodeCdr(RawPayload{{0x00, 0x01}}, decoded, nullptr));
}

TEST(RawPayload, TypeMovesBytesUntouched) {
  RawPayloadPubSubType type("rcl_interfaces::srv::dds_::GetParameters_Request_", 1024);
  EXPECT_STREQ(type.getName(), "rcl_interfaces::srv::dds_::GetParameters_Request_");
  RawPayload in = encodeCdr(exampleRequest(), nullptr);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1024);
  ASSERT_TRUE(type.serialize(&in, &payload));
  RawPayload out;
  ASSERT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(out.bytes, in.bytes);
  EXPECT_EQ(type.getSerializedSizeProvider(&in)(), in.bytes.size());
}

}  // namespace
}  // namespace cdik::ros_dds
