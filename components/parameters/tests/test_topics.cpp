// What the server publishes on topics, read by plain DDS endpoints in this process: /parameter_events
// contents, the vendor-neutral parameter topic, and ros_discovery_info.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "cdik/parameters/controller_parameters.hpp"
#include "cdik/parameters/parameter_client.hpp"
#include "cdik/parameters/ros_names.hpp"
#include "cdik/parameters/wire_conversion.hpp"
#include "cdik/ros_dds/guid.hpp"
#include "cdik/ros_dds/qos.hpp"
#include "cdik_msgs/msg/ParameterUpdateResultPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterEventPubSubTypes.h"
#include "rcl_interfaces/msg/ParameterPubSubTypes.h"
#include "rcl_interfaces/srv/GetParametersPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "support/dds_test_support.hpp"
#include "support/test_domains.hpp"

namespace cdik::parameters::testing {
namespace {

using eprosima::fastrtps::rtps::GUID_t;
using rcl_interfaces::msg::dds_::Parameter_;
using EventReader = TypedReader<rcl_interfaces::msg::dds_::ParameterEvent_PubSubType>;

std::vector<NamedValue> decoded(const std::vector<Parameter_>& wire) {
  std::vector<NamedValue> values;
  for (const Parameter_& p : wire) values.push_back({p.name(), fromWire(p.value()).value_or(ParameterValue{})});
  return values;
}

TEST(ParameterEvents, StartUpListsEveryParameterAndEachAcceptedChangeFollows) {
  TestParticipant participant(kDomainParameterEvents);
  // ROS 2's parameter-events QoS (RELIABLE, VOLATILE, KEEP_LAST 1000), created before the server starts so the
  // VOLATILE start-up event reaches it (the server waits for this reader).
  EventReader events(participant, ddsTopicName(kParameterEventsTopic),
                     ros_dds::readerQos(participant.subscriber(), "ros2_parameter_events_reader"));
  TestServer server(kDomainParameterEvents, {"--await-event-reader", "15"});

  dds::SampleInfo info;
  const auto startup = events.take(kReplyTimeout, &info);
  ASSERT_TRUE(startup);
  EXPECT_EQ(startup->node(), "/cdik");
  EXPECT_GT(startup->stamp().sec(), 1600000000);  // wall-clock time, as rclcpp stamps it
  EXPECT_TRUE(startup->changed_parameters().empty());
  EXPECT_TRUE(startup->deleted_parameters().empty());
  const std::vector<NamedValue> all = decoded(startup->new_parameters());
  std::vector<std::string> names;
  for (const NamedValue& p : all) names.push_back(p.name);
  std::vector<std::string> expected;
  for (const ParameterDeclaration& d : controllerParameterDeclarations()) expected.push_back(d.name);
  expected.push_back("robots");
  expected.push_back("topics");
  EXPECT_EQ(names, expected);
  EXPECT_EQ(all.front().value, controllerParameterValues(core::ControllerConfig{}).at("clearance"));  // typed

  ParameterClient client(participant.get(), "/cdik");
  ASSERT_TRUE(client.waitForServices(kMatchTimeout));
  // A rejected set publishes nothing: the next event is the accepted atomic pair.
  ASSERT_TRUE(client.setParameters({toWire(NamedValue{"clearance", 0.9})}, kReplyTimeout));
  const auto atomic = client.setParametersAtomically(
      {toWire(NamedValue{"clearance", 0.015}), toWire(NamedValue{"pgs_max_iterations", std::int64_t{60}})},
      kReplyTimeout);
  ASSERT_TRUE(atomic && atomic->successful());
  const auto changed = events.take(kReplyTimeout);
  ASSERT_TRUE(changed);
  EXPECT_EQ(changed->node(), "/cdik");
  EXPECT_TRUE(changed->new_parameters().empty());
  const std::vector<NamedValue> changes = decoded(changed->changed_parameters());
  ASSERT_EQ(changes.size(), 2u);
  EXPECT_EQ(changes[0].name, "clearance");
  EXPECT_EQ(changes[0].value, ParameterValue{0.015});
  EXPECT_EQ(changes[1].name, "pgs_max_iterations");
  EXPECT_EQ(changes[1].value, ParameterValue{std::int64_t{60}});
  EXPECT_FALSE(events.take(std::chrono::milliseconds(300))) << "one event per accepted set";
}

TEST(ParameterTopic, UpdatesAreAppliedOrRejectedAndEachOutcomeIsPublished) {
  TestServer server(kDomainParameterTopic);
  TestParticipant participant(kDomainParameterTopic);
  TypedReader<cdik_msgs::msg::dds_::ParameterUpdateResult_PubSubType> results(
      participant, ddsTopicName(parameterUpdateResultsTopic("/cdik")),
      ros_dds::readerQos(participant.subscriber(), "cdik_parameter_update_results_reader"));
  TypedWriter<rcl_interfaces::msg::dds_::Parameter_PubSubType> updates(
      participant, ddsTopicName(parameterUpdatesTopic("/cdik")),
      ros_dds::writerQos(participant.publisher(), "cdik_parameter_updates_writer"));
  ASSERT_TRUE(results.waitForMatch());
  ASSERT_TRUE(updates.waitForMatch());
  const ros_dds::GuidBytes writer = ros_dds::guidBytes(updates.get()->guid());

  ASSERT_TRUE(updates.write(toWire(NamedValue{"clearance", 0.02})));
  const auto accepted = results.take(kReplyTimeout);
  ASSERT_TRUE(accepted);
  EXPECT_EQ(accepted->name(), "clearance");
  EXPECT_TRUE(accepted->successful()) << accepted->reason();
  EXPECT_EQ(fromWire(accepted->value()), ParameterValue{0.02});
  EXPECT_EQ(fromWire(accepted->requested_value()), ParameterValue{0.02});
  EXPECT_EQ(accepted->request_writer_guid(), writer);
  EXPECT_EQ(accepted->request_sequence_number(), 1);
  EXPECT_TRUE(server.waitForLine("changed clearance = 0.02 (parameter topic)"));

  ASSERT_TRUE(updates.write(toWire(NamedValue{"clearance", 0.9})));
  const auto rejected = results.take(kReplyTimeout);
  ASSERT_TRUE(rejected);
  EXPECT_FALSE(rejected->successful());
  EXPECT_NE(rejected->reason().find("out of the allowed range"), std::string::npos) << rejected->reason();
  EXPECT_EQ(fromWire(rejected->value()), ParameterValue{0.02});  // the old value stays
  EXPECT_EQ(fromWire(rejected->requested_value()), ParameterValue{0.9});
  EXPECT_EQ(rejected->request_sequence_number(), 2);
  EXPECT_TRUE(server.waitForLine("rejected clearance (parameter topic): "));

  ASSERT_TRUE(updates.write(toWire(NamedValue{"loop_rate", 10.0})));
  const auto read_only = results.take(kReplyTimeout);
  ASSERT_TRUE(read_only);
  EXPECT_FALSE(read_only->successful());
  EXPECT_NE(read_only->reason().find("read-only"), std::string::npos);

  ParameterClient client(participant.get(), "/cdik");
  ASSERT_TRUE(client.waitForServices(kMatchTimeout, {"get_parameters"}));
  const auto values = client.getParameters({"clearance", "loop_rate"}, kReplyTimeout);
  ASSERT_TRUE(values && values->size() == 2);
  EXPECT_EQ(fromWire((*values)[0]), ParameterValue{0.02});
  EXPECT_EQ(fromWire((*values)[1]), controllerParameterValues(core::ControllerConfig{}).at("loop_rate"));
}

TEST(DiscoveryInfo, AnnouncesNodeCdikWithItsServiceAndTopicEndpoints) {
  TestParticipant participant(kDomainDiscoveryInfo);
  TypedReader<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_PubSubType> graph(
      participant, kDiscoveryInfoTopic, ros_dds::readerQos(participant.subscriber(), "ros2_discovery_info_reader"));
  EventReader events(participant, ddsTopicName(kParameterEventsTopic),
                     ros_dds::readerQos(participant.subscriber(), "ros2_parameter_events_reader"));
  // A plain writer on a request topic: what it matches is the server's request reader, found by discovery.
  TypedWriter<rcl_interfaces::srv::dds_::GetParameters_Request_PubSubType> request(
      participant, serviceRequestTopic("/cdik", "get_parameters"),
      ros_dds::writerQos(participant.publisher(), "ros2_services_writer"));
  TestServer server(kDomainDiscoveryInfo);
  ASSERT_TRUE(request.waitForMatch());
  ASSERT_TRUE(events.waitForMatch());
  const GUID_t request_reader = *request.matches().remotes().begin();
  const GUID_t event_writer = *events.matches().remotes().begin();

  // TRANSIENT_LOCAL + KEEP_LAST 1: the latest sample lists every entity the server registered.
  std::optional<rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_> info;
  ASSERT_TRUE(eventually(
      [&] {
        while (auto sample = graph.take(std::chrono::milliseconds(50))) info = sample;
        return info && info->node_entities_info_seq().size() == 1 &&
               info->node_entities_info_seq()[0].reader_gid_seq().size() == 7 &&
               info->node_entities_info_seq()[0].writer_gid_seq().size() == 8;
      },
      kMatchTimeout));
  const auto& node = info->node_entities_info_seq()[0];
  EXPECT_EQ(node.node_namespace().to_string(), "/");
  EXPECT_EQ(node.node_name().to_string(), "cdik");

  // The participant gid: the server's GUID prefix and the participant entity id 0.0.1.c1.
  const ros_dds::GuidBytes participant_gid = info->gid().data();
  const ros_dds::GuidBytes writer_gid = ros_dds::guidBytes(event_writer);
  EXPECT_TRUE(std::equal(participant_gid.begin(), participant_gid.begin() + 12, writer_gid.begin()));
  EXPECT_EQ((std::vector<std::uint8_t>(participant_gid.begin() + 12, participant_gid.end())),
            (std::vector<std::uint8_t>{0, 0, 1, 0xc1}));

  auto contains = [](const std::vector<rmw_dds_common::msg::dds_::Gid_>& gids, const GUID_t& guid) {
    return std::any_of(gids.begin(), gids.end(),
                       [&](const auto& gid) { return gid.data() == ros_dds::guidBytes(guid); });
  };
  EXPECT_TRUE(contains(node.reader_gid_seq(), request_reader));
  EXPECT_TRUE(contains(node.writer_gid_seq(), event_writer));
  std::set<ros_dds::GuidBytes> unique;
  for (const auto& gid : node.reader_gid_seq()) unique.insert(gid.data());
  for (const auto& gid : node.writer_gid_seq()) unique.insert(gid.data());
  EXPECT_EQ(unique.size(), 15u);
}

}  // namespace
}  // namespace cdik::parameters::testing
