#pragma once
// Tests: an OctomapMessage (as the obstacle component's fixtures build it) as the node's map intake hands it to
// the obstacle seam, arrived on `topic` at `received_ns` (CLOCK_MONOTONIC) and written at `stamp_ns`
// (CLOCK_REALTIME; 0: unknown).

#include <cstdint>
#include <string>

#include "cdik/node/obstacle_seam.hpp"
#include "cdik/obstacles/octomap_message.hpp"

namespace cdik::node::testing {

inline ObstacleMapSample mapSampleOf(const obstacles::OctomapMessage& message, std::int64_t received_ns,
                                     std::int64_t stamp_ns, const std::string& topic = "/octomap_binary") {
  ObstacleMapSample sample;
  sample.topic = topic;
  sample.frame_id = message.frame_id;
  sample.stamp_ns = stamp_ns;
  sample.received_ns = received_ns;
  sample.binary = message.binary;
  sample.id = message.id;
  sample.resolution = message.resolution;
  sample.data = message.data;
  return sample;
}

}  // namespace cdik::node::testing
