#pragma once
// The seam where obstacle ingestion (components/obstacles) plugs into the node.
//
// The node subscribes the OctoMap topics and hands every sample to an ObstacleSink (from its map intake
// thread: the sink should queue the sample for its own worker and return quickly). At every cycle boundary
// the loop asks the ObstacleProvider for the snapshot to use; the provider's handoff must be wait-free and the
// snapshot must stay alive and unchanged until the loop's next acquire() (the loop is the only caller).
//
// The node's pipeline is OctomapPipeline (octomap_pipeline.hpp: cdik::obstacles::ObstacleIngestor behind this
// seam, the scene's static OctoMaps loaded at start-up), passed as NodeOptions::obstacle_pipeline by
// apps/cdik_node.cpp. Without a factory the node runs UnbuiltObstaclePipeline: every map is refused with the
// reason "obstacle ingestion not built" (visible on the status topic) and the loop sees no dynamic obstacles.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cdik/core/dynamic_obstacles.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/node/input_rejections.hpp"

namespace cdik::node {

/// An octomap_msgs/Octomap sample as taken from DDS (the bytes are moved out of the DDS sample, not copied).
struct ObstacleMapSample {
  std::string topic;              ///< ROS topic it came from, e.g. "/octomap_binary"
  std::string frame_id;           ///< header.frame_id: the map's frame (the scene frame, or a known frame)
  std::int64_t stamp_ns = 0;      ///< header.stamp, realtime ns
  std::int64_t received_ns = 0;   ///< monotonic ns when the node took it from DDS
  bool binary = true;             ///< true: writeBinaryData() bytes; false: writeData() bytes
  std::string id;                 ///< tree type: "OcTree", "ColorOcTree", ...
  double resolution = 0.0;        ///< m
  std::vector<std::int8_t> data;  ///< the serialised tree, without a file header
};

struct ObstacleAcceptance {
  bool accepted = false;
  std::string reason;  ///< why not (shown on /cdik/status and in the log)
};

class ObstacleSink {
 public:
  virtual ~ObstacleSink() = default;
  /// Map intake thread. Refuse at once what is visibly wrong; later failures (decoding) go to the
  /// RejectionReporter the pipeline was built with.
  virtual ObstacleAcceptance submit(ObstacleMapSample&& sample) = 0;
};

/// What the loop uses in one cycle.
struct ObstacleView {
  const core::DynamicObstacleSource* source = nullptr;  ///< nullptr: no dynamic obstacles
  std::uint64_t version = 0;  ///< the dynamic map in use (0: none yet); increases with each new snapshot
  double map_age_s = -1.0;    ///< s since that map was taken from DDS; -1: no map
  std::int64_t stamp_ns = 0;  ///< that map's header.stamp (CLOCK_REALTIME ns, its write); 0: none / unknown
  bool stale = false;         ///< map_age_s > obstacle_timeout (when the timeout is > 0)
  bool hold = false;          ///< the pipeline asks the loop to hold (e.g. no map yet, if it is configured so)
};

class ObstacleProvider {
 public:
  virtual ~ObstacleProvider() = default;
  /// Loop thread only, once per cycle: the newest snapshot at monotonic time `now_ns` (CLOCK_MONOTONIC, the
  /// clock of std::chrono::steady_clock and of ObstacleMapSample::received_ns), staleness judged against
  /// `obstacle_timeout_s` (the controller parameter, 0: never stale). Must not allocate, lock or throw.
  /// The loop holds when `hold` is set, or when `stale` is set and obstacles.on_stale is hold.
  virtual ObstacleView acquire(std::int64_t now_ns, double obstacle_timeout_s) noexcept = 0;
};

class ObstaclePipeline : public ObstacleSink, public ObstacleProvider {};

/// What the node gives a pipeline factory: the scene (frames, model) and where to report refused maps.
struct ObstaclePipelineContext {
  const core::SceneFile* scene = nullptr;
  const core::SceneModel* model = nullptr;
  RejectionReporter* rejections = nullptr;
  /// Maps with a larger payload are refused with the reason, bytes (obstacles.max_map_bytes); 0: the pipeline's own.
  std::size_t max_map_bytes = 0;
};

using ObstaclePipelineFactory = std::function<std::unique_ptr<ObstaclePipeline>(const ObstaclePipelineContext&)>;

/// The default until components/obstacles lands: refuses every map, provides no obstacles.
class UnbuiltObstaclePipeline final : public ObstaclePipeline {
 public:
  static constexpr const char* kReason = "obstacle ingestion not built";
  ObstacleAcceptance submit(ObstacleMapSample&& sample) override;
  ObstacleView acquire(std::int64_t, double) noexcept override { return {}; }
};

std::unique_ptr<ObstaclePipeline> makeUnbuiltObstaclePipeline(const ObstaclePipelineContext& context);

}  // namespace cdik::node
