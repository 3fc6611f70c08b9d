// Test helper: publishes octomap_msgs/Octomap samples (arbitrary payload bytes) on /octomap_binary with the
// obstacle writer profile, waiting for the node's reader first and for acknowledgement after each write (a
// newer KEEP_LAST 1 sample would replace one still in transfer). Used to check the obstacle seam: until
// components/obstacles lands the node refuses every map with "obstacle ingestion not built".
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "../apps/app_support.hpp"
#include "cdik/node/clock.hpp"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"

int main(int argc, char** argv) {
  using namespace cdik;
  namespace fdds = eprosima::fastdds::dds;
  CLI::App app{"publishes test OctoMap samples"};
  apps::DdsOptions dds;
  apps::addDdsOptions(app, dds);
  std::string topic = "/octomap_binary";
  std::size_t bytes = 4096;
  int count = 3;
  double interval = 0.1;
  app.add_option("--topic", topic, "map topic");
  app.add_option("--bytes", bytes, "payload size");
  app.add_option("--count", count, "maps to write");
  app.add_option("--interval", interval, "s between maps");
  CLI11_PARSE(app, argc, argv);
  try {
    apps::AppParticipant participant(dds, "cdik_test_map_publisher");
    fdds::TypeSupport type(new octomap_msgs::msg::dds_::Octomap_PubSubType());
    fdds::DataWriter* writer = node::dds::createWriter(
        participant.publisher, node::dds::createTopic(participant.participant, topic, type),
        node::dds::writerQos(participant.publisher, "cdik_obstacle_writer"), "cdik_obstacle_writer");
    const bool matched = apps::waitUntil(
        [&] {
          fdds::PublicationMatchedStatus status;
          writer->get_publication_matched_status(status);
          return status.current_count > 0;
        },
        30.0);
    if (!matched) {
      std::fprintf(stderr, "map_publisher: no reader of %s matched\n", topic.c_str());
      return 1;
    }
    octomap_msgs::msg::dds_::Octomap_ map;
    map.header().frame_id("world");
    map.binary(true);
    map.id("OcTree");
    map.resolution(0.05);
    map.data(std::vector<int8_t>(bytes, 0x5a));
    for (int i = 0; i < count; ++i) {
      const std::int64_t now = node::realtimeNs();
      map.header().stamp().sec(static_cast<std::int32_t>(now / node::kNanosPerSecond));
      map.header().stamp().nanosec(static_cast<std::uint32_t>(now % node::kNanosPerSecond));
      if (!writer->write(&map)) std::fprintf(stderr, "map_publisher: write failed\n");
      writer->wait_for_acknowledgments(node::dds::toDuration(5.0));
      std::this_thread::sleep_for(std::chrono::duration<double>(interval));
    }
    std::printf("map_publisher: %d maps of %zu bytes written\n", count, bytes);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map_publisher: %s\n", error.what());
    return 1;
  }
  return 0;
}
