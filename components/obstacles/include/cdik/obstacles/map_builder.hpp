#pragma once
// One message -> one map's collision representation: checks the fields and the frame, decodes the payload in a
// single streaming pass that keeps only the occupied leaves inside the crop, merges them into boxes and builds
// the query tree. Runs on the ingestor's worker (or at start-up for static maps). Never throws on bad input:
// every rejection comes back as a reason.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "cdik/obstacles/box_field.hpp"
#include "cdik/obstacles/octomap_message.hpp"
#include "cdik/obstacles/scene_frames.hpp"

namespace cdik::obstacles {

struct MapBuildOptions {
  std::size_t max_payload_bytes = std::size_t{64} << 20;  ///< larger payloads are rejected, bytes
  /// A leaf is an obstacle when its occupancy probability is >= this (octomap's isNodeOccupied), in (0, 1).
  double occupancy_threshold = 0.5;
  std::size_t max_boxes = 500'000;  ///< more merged boxes inside the crop than this: rejected (memory bound)

  /// Throws std::invalid_argument naming the field when a value is out of range.
  void validate() const;
};

/// What a map is placed into: the known frames and the crop (both in the scene frame S).
struct MapContext {
  FrameTable frames;
  std::vector<CropSphere> crop_S;  ///< empty: no crop (every occupied leaf is kept)
};

struct MapBuildStats {
  std::size_t payload_bytes = 0;
  std::size_t tree_leaves = 0;      ///< every leaf of the tree
  std::size_t occupied_leaves = 0;  ///< occupied leaves inside the crop
  std::size_t boxes = 0;            ///< after merging
  double decode_ms = 0.0;           ///< streaming decode + crop
  double merge_ms = 0.0;
  double tree_ms = 0.0;
  double total_ms = 0.0;
};

struct MapBuildResult {
  std::shared_ptr<const BoxField> field;  ///< null when rejected
  std::string error;                      ///< why it was rejected (empty when accepted)
  MapBuildStats stats;
  Eigen::Isometry3d X_SM = Eigen::Isometry3d::Identity();
};

MapBuildResult buildObstacleMap(const OctomapMessage& message, const MapBuildOptions& options,
                                const MapContext& context) noexcept;

}  // namespace cdik::obstacles
