// CDR round trips through the generated PubSubTypes: every field set to a non-default value comes back
// equal. The generated operator== compares every member; the spot checks name the field that broke.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cdik_msgs/msg/StatusPubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "pubsub_test_util.h"
#include "rcl_interfaces/msg/ParameterEventPubSubTypes.h"
#include "rcl_interfaces/srv/SetParametersPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

using cdik::msgs::testing::RoundTrip;
using cdik::msgs::testing::SerializeWithPubSubType;

// ParameterType values from rcl_interfaces/msg/ParameterType.
constexpr uint8_t kParameterBool = 1;
constexpr uint8_t kParameterInteger = 2;
constexpr uint8_t kParameterDouble = 3;
constexpr uint8_t kParameterString = 4;
constexpr uint8_t kParameterByteArray = 5;
constexpr uint8_t kParameterBoolArray = 6;
constexpr uint8_t kParameterIntegerArray = 7;
constexpr uint8_t kParameterDoubleArray = 8;
constexpr uint8_t kParameterStringArray = 9;

std_msgs::msg::dds_::Header_ MakeHeader(const std::string& frame_id) {
  std_msgs::msg::dds_::Header_ header;
  header.stamp().sec(1'700'000'123);
  header.stamp().nanosec(987'654'321);
  header.frame_id(frame_id);
  return header;
}

rmw_dds_common::msg::dds_::Gid_ MakeGid(uint8_t first_byte) {
  rmw_dds_common::msg::dds_::Gid_ gid;
  for (size_t i = 0; i < gid.data().size(); ++i) {
    gid.data()[i] = static_cast<uint8_t>(first_byte + i);
  }
  return gid;
}

// A Parameter whose value has the given type; every value field is filled anyway, because the
// wire carries all of them whatever the type says.
rcl_interfaces::msg::dds_::Parameter_ MakeParameter(const std::string& name, uint8_t type) {
  rcl_interfaces::msg::dds_::Parameter_ parameter;
  parameter.name(name);
  rcl_interfaces::msg::dds_::ParameterValue_& value = parameter.value();
  value.type(type);
  value.bool_value(true);
  value.integer_value(-9'000'000'000LL);
  value.double_value(0.125);
  value.string_value("value of " + name);
  value.byte_array_value({0x00, 0x7f, 0x80, 0xff});
  value.bool_array_value({true, false, true});
  value.integer_array_value({1, -2, 3'000'000'000LL});
  value.double_array_value({-1.5, 2.25});
  value.string_array_value({"a", "", "ccc"});
  return parameter;
}

TEST(RoundTrip, PoseStamped) {
  geometry_msgs::msg::dds_::PoseStamped_ pose;
  pose.header(MakeHeader("base_link"));
  pose.pose().position().x(0.4);
  pose.pose().position().y(-0.2);
  pose.pose().position().z(1.1);
  pose.pose().orientation().x(0.1);
  pose.pose().orientation().y(0.2);
  pose.pose().orientation().z(0.3);
  pose.pose().orientation().w(0.927);

  const auto decoded = RoundTrip<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(pose);
  EXPECT_EQ(decoded.header().stamp().sec(), 1'700'000'123);
  EXPECT_EQ(decoded.header().stamp().nanosec(), 987'654'321u);
  EXPECT_EQ(decoded.header().frame_id(), "base_link");
  EXPECT_EQ(decoded.pose().position().z(), 1.1);
  EXPECT_EQ(decoded.pose().orientation().w(), 0.927);
  EXPECT_TRUE(decoded == pose);
}

TEST(RoundTrip, JointState) {
  sensor_msgs::msg::dds_::JointState_ joints;
  joints.header(MakeHeader("base"));
  joints.name({"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"});
  joints.position({0.0, -1.57, 1.2, -3.14159, 0.5, 6.0});
  joints.velocity({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  joints.effort({});  // ROS allows an empty effort with non-empty positions

  const auto decoded = RoundTrip<sensor_msgs::msg::dds_::JointState_PubSubType>(joints);
  EXPECT_EQ(decoded.name(), joints.name());
  EXPECT_EQ(decoded.position(), joints.position());
  EXPECT_EQ(decoded.velocity(), joints.velocity());
  EXPECT_TRUE(decoded.effort().empty());
  EXPECT_TRUE(decoded == joints);
}

TEST(RoundTrip, OctomapWithOneMebibyteOfData) {
  constexpr size_t kDataBytes = size_t{1} << 20;
  octomap_msgs::msg::dds_::Octomap_ map;
  map.header(MakeHeader("map"));
  map.binary(true);
  map.id("OcTree");
  map.resolution(0.05);
  std::vector<int8_t> data(kDataBytes);
  for (size_t i = 0; i < data.size(); ++i) {
    // Every byte value, negative ones included, at positions that are not a multiple of 256 apart.
    data[i] = static_cast<int8_t>((i * 7 + i / 256) & 0xff);
  }
  map.data(data);

  const std::vector<uint8_t> bytes = SerializeWithPubSubType<octomap_msgs::msg::dds_::Octomap_PubSubType>(map);
  // 4 encapsulation + stamp 8 + "map" (4 + 4) + binary 1 + pad 3 + "OcTree" (4 + 7) + pad 1 + resolution 8
  // + count 4 = 48 bytes before the data: one byte per int8 element after that.
  EXPECT_EQ(bytes.size(), 48 + kDataBytes);

  const auto decoded = RoundTrip<octomap_msgs::msg::dds_::Octomap_PubSubType>(map);
  EXPECT_TRUE(decoded.binary());
  EXPECT_EQ(decoded.id(), "OcTree");
  EXPECT_EQ(decoded.resolution(), 0.05);
  EXPECT_EQ(decoded.data().size(), kDataBytes);
  EXPECT_TRUE(decoded.data() == data);
  EXPECT_TRUE(decoded == map);
}

TEST(RoundTrip, ParameterEvent) {
  rcl_interfaces::msg::dds_::ParameterEvent_ event;
  event.stamp().sec(42);
  event.stamp().nanosec(7);
  event.node("/cdik");
  event.new_parameters({MakeParameter("control.rate_hz", kParameterDouble),
                        MakeParameter("chains", kParameterStringArray), MakeParameter("enabled", kParameterBool)});
  event.changed_parameters({MakeParameter("max_iterations", kParameterInteger),
                            MakeParameter("frame", kParameterString), MakeParameter("blob", kParameterByteArray),
                            MakeParameter("flags", kParameterBoolArray), MakeParameter("ids", kParameterIntegerArray),
                            MakeParameter("gains", kParameterDoubleArray)});
  event.deleted_parameters({MakeParameter("old", 0)});

  const auto decoded = RoundTrip<rcl_interfaces::msg::dds_::ParameterEvent_PubSubType>(event);
  EXPECT_EQ(decoded.node(), "/cdik");
  ASSERT_EQ(decoded.changed_parameters().size(), 6u);
  const auto& blob = decoded.changed_parameters()[2].value();
  EXPECT_EQ(blob.type(), kParameterByteArray);
  EXPECT_EQ(blob.byte_array_value(), (std::vector<uint8_t>{0x00, 0x7f, 0x80, 0xff}));
  EXPECT_EQ(blob.bool_array_value(), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(blob.integer_array_value()[2], 3'000'000'000LL);
  EXPECT_EQ(blob.string_array_value()[1], "");
  EXPECT_TRUE(decoded == event);
}

TEST(RoundTrip, SetParametersRequestAndResponse) {
  rcl_interfaces::srv::dds_::SetParameters_Request_ request;
  request.parameters({MakeParameter("control.rate_hz", kParameterDouble), MakeParameter("frame", kParameterString)});
  const auto decoded_request = RoundTrip<rcl_interfaces::srv::dds_::SetParameters_Request_PubSubType>(request);
  ASSERT_EQ(decoded_request.parameters().size(), 2u);
  EXPECT_EQ(decoded_request.parameters()[1].name(), "frame");
  EXPECT_TRUE(decoded_request == request);

  rcl_interfaces::srv::dds_::SetParameters_Response_ response;
  rcl_interfaces::msg::dds_::SetParametersResult_ accepted;
  accepted.successful(true);
  rcl_interfaces::msg::dds_::SetParametersResult_ refused;
  refused.successful(false);
  refused.reason("frame is read-only");
  response.results({accepted, refused});
  const auto decoded_response = RoundTrip<rcl_interfaces::srv::dds_::SetParameters_Response_PubSubType>(response);
  ASSERT_EQ(decoded_response.results().size(), 2u);
  EXPECT_TRUE(decoded_response.results()[0].successful());
  EXPECT_FALSE(decoded_response.results()[1].successful());
  EXPECT_EQ(decoded_response.results()[1].reason(), "frame is read-only");
  EXPECT_TRUE(decoded_response == response);
}

TEST(RoundTrip, ParticipantEntitiesInfo) {
  rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ info;
  info.gid(MakeGid(0x01));
  rmw_dds_common::msg::dds_::NodeEntitiesInfo_ cdik_node;
  cdik_node.node_namespace("/");
  cdik_node.node_name("cdik");
  cdik_node.reader_gid_seq({MakeGid(0x20), MakeGid(0x30)});
  cdik_node.writer_gid_seq({MakeGid(0x40), MakeGid(0x50), MakeGid(0x60)});
  rmw_dds_common::msg::dds_::NodeEntitiesInfo_ idle_node;
  idle_node.node_namespace("/robot/ns");
  idle_node.node_name(std::string(256, 'n'));  // the longest name a bounded string<256> holds
  info.node_entities_info_seq({cdik_node, idle_node});

  const auto decoded = RoundTrip<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType>(info);
  EXPECT_EQ(decoded.gid().data(), info.gid().data());
  ASSERT_EQ(decoded.node_entities_info_seq().size(), 2u);
  const auto& node = decoded.node_entities_info_seq()[0];
  EXPECT_EQ(std::string(node.node_name().c_str()), "cdik");
  EXPECT_EQ(node.reader_gid_seq().size(), 2u);
  EXPECT_EQ(node.writer_gid_seq().size(), 3u);
  EXPECT_EQ(node.writer_gid_seq()[2].data()[15], 0x60 + 15);
  EXPECT_EQ(decoded.node_entities_info_seq()[1].node_name().size(), 256u);
  EXPECT_TRUE(decoded == info);
}

TEST(RoundTrip, CdikStatus) {
  cdik_msgs::msg::dds_::Status_ status;
  status.header(MakeHeader("base"));
  status.state(2);  // HOLDING
  cdik_msgs::msg::dds_::ChainStatus_ left;
  left.chain("left_arm");
  left.min_distance(0.0321);
  left.closest_pair("left_wrist/table");
  left.constraints_active(true);
  left.contact_count(3);
  left.pgs_iterations(17);
  left.pgs_residual(1.5e-7);
  left.min_self_distance(0.21);
  left.closest_self_pair("left/wrist_3_link - right/wrist_3_link");
  left.target_valid(true);
  left.position_error_m(0.0012);
  left.orientation_error_rad(0.004);
  left.condition("blocked");
  left.blocking_pair("left/forearm_link - table");
  left.condition_episodes(2);
  cdik_msgs::msg::dds_::ChainStatus_ right;
  right.chain("right_arm");
  right.min_distance(0.75);
  right.closest_pair("right_elbow/wall");
  right.pgs_residual(0.0);
  right.condition("out of reach");
  right.beyond_reach_m(8.55);
  status.chains({left, right});
  status.ik_time_us(85.5);
  status.cds_time_us(210.25);
  status.cycle_time_us(412.0);
  status.cycle_count(123'456'789'012ULL);
  status.overrun_count(4);
  status.deadline_miss_count(2);
  status.map_age_s(0.8);
  status.last_rejected_input("target_pose");
  status.last_rejection_reason("frame_id 'odom' is not the base frame");
  status.command_deadline_miss_count(1);
  status.rejected_input_count(9);
  status.wakeup_jitter_p99_us(61.5);
  status.wakeup_jitter_max_us(950.0);
  status.publish_time_us(88.0);
  status.step_status("ok");
  status.hold_reason("no operator pose for 12 ms");
  status.parameter_change(3);
  status.parameter_received_cycle(1'000'001ULL);
  status.parameter_adopted_cycle(1'000'002ULL);
  status.parameter_adoption_delay_us(5210.5);

  const auto decoded = RoundTrip<cdik_msgs::msg::dds_::Status_PubSubType>(status);
  EXPECT_EQ(decoded.state(), 2);
  ASSERT_EQ(decoded.chains().size(), 2u);
  EXPECT_EQ(decoded.chains()[0].closest_pair(), "left_wrist/table");
  EXPECT_EQ(decoded.chains()[0].pgs_iterations(), 17u);
  EXPECT_EQ(decoded.cycle_count(), 123'456'789'012ULL);
  EXPECT_EQ(decoded.last_rejection_reason(), "frame_id 'odom' is not the base frame");
  EXPECT_EQ(decoded.chains()[0].closest_self_pair(), "left/wrist_3_link - right/wrist_3_link");
  EXPECT_TRUE(decoded.chains()[0].target_valid());
  EXPECT_FALSE(decoded.chains()[1].target_valid());
  EXPECT_EQ(decoded.chains()[0].condition(), "blocked");
  EXPECT_EQ(decoded.chains()[0].blocking_pair(), "left/forearm_link - table");
  EXPECT_EQ(decoded.chains()[0].condition_episodes(), 2u);
  EXPECT_EQ(decoded.chains()[1].condition(), "out of reach");
  EXPECT_DOUBLE_EQ(decoded.chains()[1].beyond_reach_m(), 8.55);
  EXPECT_EQ(decoded.rejected_input_count(), 9u);
  EXPECT_EQ(decoded.hold_reason(), "no operator pose for 12 ms");
  EXPECT_EQ(decoded.parameter_change(), 3u);
  EXPECT_EQ(decoded.parameter_received_cycle(), 1'000'001ULL);
  EXPECT_EQ(decoded.parameter_adopted_cycle(), 1'000'002ULL);
  EXPECT_DOUBLE_EQ(decoded.parameter_adoption_delay_us(), 5210.5);
  EXPECT_TRUE(decoded == status);
}

// The equality the tests above rely on must see a difference in the last field of the largest type.
TEST(RoundTrip, GeneratedEqualityNoticesTheLastField) {
  cdik_msgs::msg::dds_::Status_ status;
  status.parameter_adoption_delay_us(1.0);
  cdik_msgs::msg::dds_::Status_ other = status;
  EXPECT_TRUE(other == status);
  other.parameter_adoption_delay_us(2.0);
  EXPECT_FALSE(other == status);
}

}  // namespace
