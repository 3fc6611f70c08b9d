// Test and benchmark helper: publishes octomap_msgs/Octomap samples on /octomap_binary with the obstacle writer
// profile, as octomap_server would (binary OcTree payload, header.stamp = the write time). The map is built once
// with octomap: occupied boxes (--box, scene-frame corners), optionally padded with scattered voxels far from any
// robot (--pad-bytes: a large map of which the node keeps little, as a room-sized map would be), optionally
// spoiled (--spoil truncate: the tree ends early; garbage: random bytes) or in another frame (--frame). Waits for
// the node's reader first; with --wait-ack (default) waits for acknowledgement after each write (a newer
// KEEP_LAST 1 sample would replace one still in transfer). --rate writes periodically (absolute-time sleeps).
#include <time.h>

#include <octomap/OcTree.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <thread>

#include "../apps/app_support.hpp"
#include "cdik/node/clock.hpp"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"

namespace {

using namespace cdik;

void fillBox(octomap::OcTree& tree, const std::vector<double>& corners) {
  // Every voxel whose centre is inside [min, max] (the corners, m) is occupied.
  const double res = tree.getResolution();
  for (double x = corners[0] + res / 2; x < corners[3]; x += res) {
    for (double y = corners[1] + res / 2; y < corners[4]; y += res) {
      for (double z = corners[2] + res / 2; z < corners[5]; z += res) tree.updateNode(x, y, z, true, true);
    }
  }
}

std::string payload(const octomap::OcTree& tree) {
  std::stringstream stream;
  tree.writeBinaryData(stream);
  return stream.str();
}

}  // namespace

int main(int argc, char** argv) {
  namespace fdds = eprosima::fastdds::dds;
  CLI::App app{"publishes OctoMaps for the node's tests and benchmarks"};
  apps::DdsOptions dds;
  apps::addDdsOptions(app, dds);
  std::string topic = "/octomap_binary";
  std::string frame = "world";
  double resolution = 0.02;
  std::vector<std::vector<double>> boxes;
  std::size_t pad_bytes = 0;
  std::size_t random_bytes = 0;
  std::string spoil = "none";
  int count = 1;
  double rate = 0.0;
  double interval = 0.1;
  double duration = 0.0;
  bool no_wait_ack = false;
  double linger = 0.0;
  std::vector<std::string> variants;
  app.add_option("--topic", topic, "map topic");
  app.add_option("--frame", frame, "header.frame_id");
  app.add_option("--resolution", resolution, "voxel edge, m")->check(CLI::PositiveNumber);
  app.add_option("--box", boxes, "occupied box: xmin,ymin,zmin,xmax,ymax,zmax in m (repeatable)")
      ->delimiter(',')
      ->expected(6)
      ->allow_extra_args(false);
  app.add_option("--pad-bytes", pad_bytes, "add scattered voxels 6-16 m away until the payload has this many bytes");
  app.add_option("--random-bytes", random_bytes, "no tree: this many arbitrary bytes (the seam's old test)");
  app.add_option("--spoil", spoil, "none, truncate (the tree ends early), garbage (random bytes)")
      ->check(CLI::IsMember({"none", "truncate", "garbage"}));
  app.add_option("--count", count, "maps to write (0: until --duration)");
  app.add_option("--rate", rate, "maps per second (absolute-time schedule); 0: --interval after each write");
  app.add_option("--interval", interval, "s between maps (without --rate)");
  app.add_option("--duration", duration, "s to keep writing with --count 0");
  app.add_flag("--no-wait-ack", no_wait_ack, "do not wait for acknowledgement after each write");
  app.add_option("--linger", linger, "s to stay matched after the last write");
  app.add_option("--variants", variants,
                 "write these in turn instead (count = their number): good, truncate, garbage, frame:NAME")
      ->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  const std::atomic<bool>& stop = apps::installStopSignals();
  try {
    std::string bytes;
    if (random_bytes > 0) {
      bytes.assign(random_bytes, '\x5a');
    } else {
      octomap::OcTree tree(resolution);
      for (const auto& box : boxes) fillBox(tree, box);
      std::mt19937 random(7);
      std::uniform_real_distribution<double> far(6.0, 16.0);
      std::uniform_real_distribution<double> height(0.0, 3.0);
      bytes = payload(tree);
      while (bytes.size() < pad_bytes) {
        for (int i = 0; i < 4000; ++i) tree.updateNode(far(random), far(random), height(random), true, true);
        bytes = payload(tree);
      }
    }
    auto spoiled = [](std::string data, const std::string& how) {
      if (how == "truncate") data.resize(data.size() * 2 / 3);
      if (how == "garbage") {
        std::mt19937 random(11);
        for (char& c : data) c = static_cast<char>(random() & 0xff);
      }
      return data;
    };
    const std::string good = bytes;
    bytes = spoiled(bytes, spoil);
    for (const std::string& variant : variants) {
      if (variant != "good" && variant != "truncate" && variant != "garbage" && variant.rfind("frame:", 0) != 0) {
        throw std::invalid_argument("--variants: '" + variant + "'; allowed: good, truncate, garbage, frame:NAME");
      }
    }
    if (!variants.empty()) count = static_cast<int>(variants.size());

    apps::AppParticipant participant(dds, "cdik_test_map_publisher");
    fdds::TypeSupport type(new octomap_msgs::msg::dds_::Octomap_PubSubType());
    fdds::DataWriter* writer = node::dds::createWriter(
        participant.publisher, node::dds::createRosTopic(participant.participant, topic, type),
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
    map.header().frame_id(frame);
    map.binary(true);
    map.id("OcTree");
    map.resolution(resolution);
    map.data(std::vector<int8_t>(bytes.begin(), bytes.end()));
    std::printf("map_publisher: writing %zu-byte maps (frame %s, %zu boxes, spoil %s)\n", bytes.size(), frame.c_str(),
                boxes.size(), spoil.c_str());
    std::fflush(stdout);

    const std::int64_t start = node::monotonicNs();
    const std::int64_t period = rate > 0.0 ? node::secondsToNs(1.0 / rate) : 0;
    std::int64_t next = start;
    int written = 0;
    int unacknowledged = 0;
    double write_ms_max = 0.0;
    while (!stop.load() && (count > 0 ? written < count : node::monotonicNs() - start < node::secondsToNs(duration))) {
      if (period > 0) {
        const timespec at = node::toTimespec(next);
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
        }
        next += period;
      }
      if (!variants.empty()) {
        const std::string& variant = variants[static_cast<std::size_t>(written)];
        const bool frame_variant = variant.rfind("frame:", 0) == 0;
        const std::string data = spoiled(good, frame_variant ? "none" : variant);
        map.data(std::vector<int8_t>(data.begin(), data.end()));
        map.header().frame_id(frame_variant ? variant.substr(6) : frame);
        std::printf("map_publisher: writing %s (%zu bytes)\n", variant.c_str(), data.size());
        std::fflush(stdout);
      }
      const std::int64_t now = node::realtimeNs();
      map.header().stamp().sec(static_cast<std::int32_t>(now / node::kNanosPerSecond));
      map.header().stamp().nanosec(static_cast<std::uint32_t>(now % node::kNanosPerSecond));
      const std::int64_t t0 = node::monotonicNs();
      if (!writer->write(&map)) std::fprintf(stderr, "map_publisher: write failed\n");
      write_ms_max = std::max(write_ms_max, node::nsToSeconds(node::monotonicNs() - t0) * 1e3);
      ++written;
      if (!no_wait_ack) {
        const double wait = period > 0 ? std::max(0.001, node::nsToSeconds(period) * 0.9) : 5.0;
        if (writer->wait_for_acknowledgments(node::dds::toDuration(wait)) !=
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          ++unacknowledged;
        }
      }
      if (period == 0 && (count == 0 || written < count)) {
        std::this_thread::sleep_for(std::chrono::duration<double>(interval));
      }
    }
    if (linger > 0.0) apps::waitUntil([] { return false; }, linger);
    std::printf(
        "map_publisher: %d maps of %zu bytes written in %.2f s (write() max %.2f ms, %d not acknowledged in "
        "time)\n",
        written, bytes.size(), node::nsToSeconds(node::monotonicNs() - start), write_ms_max, unacknowledged);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "map_publisher: %s\n", error.what());
    return 1;
  }
  return 0;
}
