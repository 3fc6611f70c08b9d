// TolerantPubSubType: a payload that does not decode gives the default message, deserialize() false and its size
// in undecodedPayloadBytes(); a good one decodes as the generated type support does and clears it.
#include <gtest/gtest.h>

#include <cstring>

#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

namespace cdik::ros_dds {
namespace {

using Pose = geometry_msgs::msg::dds_::PoseStamped_;
using PoseType = geometry_msgs::msg::dds_::PoseStamped_PubSubType;

TEST(TolerantTypeSupport, AnUndecodablePayloadIsAnEmptySampleAndSaysSo) {
  TolerantPubSubType<PoseType> type;
  Pose good;
  good.header().frame_id("world");
  good.pose().position().x(0.25);
  good.pose().orientation().w(1.0);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&good, &payload));

  Pose out;
  out.pose().position().x(7.0);  // what a previous sample left
  eprosima::fastrtps::rtps::SerializedPayload_t bad(64);
  std::memcpy(bad.data, payload.data, 8);
  bad.data[0] = 0x01;  // not a CDR encapsulation fastcdr reads: it throws, which the generated type does not catch
  bad.length = 8;
  EXPECT_FALSE(type.deserialize(&bad, &out));
  EXPECT_EQ(undecodedPayloadBytes(), 8u);
  EXPECT_EQ(out.pose().position().x(), 0.0);
  EXPECT_EQ(out.header().frame_id(), "");

  bad.data[0] = payload.data[0];
  bad.length = 6;  // cut inside the header: not enough bytes
  EXPECT_FALSE(type.deserialize(&bad, &out));
  EXPECT_EQ(undecodedPayloadBytes(), 6u);

  EXPECT_TRUE(type.deserialize(&payload, &out));
  EXPECT_EQ(undecodedPayloadBytes(), 0u);
  EXPECT_EQ(out.header().frame_id(), "world");
  EXPECT_EQ(out.pose().position().x(), 0.25);
}

}  // namespace
}  // namespace cdik::ros_dds
