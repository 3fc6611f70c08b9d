// ROS 2 names as rcl resolves and validates them (one account for the node and the parameter server).
#include <gtest/gtest.h>

#include <stdexcept>

#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/names.hpp"

namespace cdik::ros_dds {
namespace {

TEST(RosNames, FullyQualifiedNodeNames) {
  EXPECT_EQ(fullyQualifiedNodeName("/", "cdik"), "/cdik");
  EXPECT_EQ(fullyQualifiedNodeName("/arm", "cdik"), "/arm/cdik");
  EXPECT_EQ(fullyQualifiedNodeName("/arm/", "cdik"), "/arm/cdik");
  EXPECT_THROW(fullyQualifiedNodeName("arm", "cdik"), std::invalid_argument);
  EXPECT_THROW(fullyQualifiedNodeName("/", ""), std::invalid_argument);
  EXPECT_THROW(fullyQualifiedNodeName("/", "a/b"), std::invalid_argument);
  EXPECT_THROW(fullyQualifiedNodeName("/", "9lives"), std::invalid_argument);
  EXPECT_THROW(fullyQualifiedNodeName("/a//b", "cdik"), std::invalid_argument);
}

TEST(RosNames, ResolveAsRclDoes) {
  EXPECT_EQ(resolveName("/cdik/status", "/arm/cdik"), "/cdik/status");
  EXPECT_EQ(resolveName("joint_states", "/arm/cdik"), "/arm/joint_states");
  EXPECT_EQ(resolveName("joint_states", "/cdik"), "/joint_states");
  EXPECT_EQ(resolveName("~/status", "/arm/cdik"), "/arm/cdik/status");
  EXPECT_THROW(resolveName("a b", "/cdik"), std::invalid_argument);
  EXPECT_THROW(resolveName("/a/", "/cdik"), std::invalid_argument);
  EXPECT_THROW(resolveName("/1a", "/cdik"), std::invalid_argument);
}

TEST(RosNames, DdsTopicsOfTopicsAndServices) {
  EXPECT_EQ(ddsTopicName("/cdik/joint_command"), "rt/cdik/joint_command");
  // A relative name is resolved first: silently adding '/' would put it in the wrong namespace.
  EXPECT_THROW(ddsTopicName("cdik/status"), std::invalid_argument);
  EXPECT_EQ(serviceRequestTopic("/cdik", "set_parameters"), "rq/cdik/set_parametersRequest");
  EXPECT_EQ(serviceReplyTopic("/arm/cdik", "get_parameters"), "rr/arm/cdik/get_parametersReply");
}

TEST(Guids, BytesRoundTripAndNotations) {
  eprosima::fastrtps::rtps::GUID_t guid;
  for (int i = 0; i < 12; ++i) guid.guidPrefix.value[i] = static_cast<eprosima::fastrtps::rtps::octet>(i + 1);
  guid.entityId.value[0] = 0;
  guid.entityId.value[1] = 0;
  guid.entityId.value[2] = 1;
  guid.entityId.value[3] = 0xc1;
  const GuidBytes bytes = guidBytes(guid);
  EXPECT_EQ(bytes[0], 1);
  EXPECT_EQ(bytes[15], 0xc1);
  EXPECT_EQ(guidFromBytes(bytes), guid);
  EXPECT_EQ(guidHex(guid), "0102030405060708090a0b0c.000001c1");
}

TEST(Guids, VendorsByRtpsId) {
  EXPECT_EQ(vendorOf({0x01, 0x0f}), Vendor::kEProsima);
  EXPECT_EQ(vendorOf({0x01, 0x10}), Vendor::kCyclone);
  EXPECT_EQ(vendorOf({0x00, 0x00}), Vendor::kUnknown);
  EXPECT_EQ(vendorOf({0x01, 0x01}), Vendor::kOther);
}

}  // namespace
}  // namespace cdik::ros_dds
