#pragma once
// The visual topics (node config `visual:`), for RViz, Foxglove and cdik-view: /robot_description (the scene's
// URDF, TRANSIENT_LOCAL), /tf_static (fixed frames, chain mounts, obstacles), /tf (every actuated joint at the
// commanded q, stamped with that cycle's joint command stamp) and /cdik/markers (visualization_msgs/MarkerArray:
// obstacles, the OctoMap boxes in use, the contacts with their distances coloured against rho_0, each tool and
// its target). Off the 125 Hz path: a thread of its own asks the loop for a snapshot at visual.rate (the loop
// copies one only when asked: visual_snapshots in control_loop.hpp) and does all the formatting and writing.
// It runs at loop.dds_priority like the other threads that write on the loop's participant (node.cpp).

#include <fastdds/dds/publisher/DataWriter.hpp>

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/node/control_loop.hpp"
#include "cdik/node/visual_output.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"
#include "cdik/visual/scene_frames.hpp"
#include "tf2_msgs/msg/TFMessage.h"
#include "visualization_msgs/msg/MarkerArray.h"
#include "visualization_msgs_humble/msg/MarkerArray.h"

namespace cdik::node {

struct VisualWriters {
  eprosima::fastdds::dds::DataWriter* robot_description = nullptr;  ///< std_msgs/String
  eprosima::fastdds::dds::DataWriter* tf_static = nullptr;          ///< tf2_msgs/TFMessage
  eprosima::fastdds::dds::DataWriter* tf = nullptr;                 ///< tf2_msgs/TFMessage
  eprosima::fastdds::dds::DataWriter* markers = nullptr;            ///< visualization_msgs/MarkerArray
  bool humble_markers = false;  ///< the writer's type is Humble's Marker layout (visualization_msgs_humble)
};

struct VisualSettings {
  double rate_hz = 30.0;      ///< /tf and the moving markers, Hz
  double map_period_s = 2.0;  ///< the obstacle and map markers again at least this often, s (and on a new map)
  int max_map_boxes = 20000;  ///< OctoMap boxes drawn at most (the nearest to the robots' bases first)
};

/// The occupied boxes the loop avoids now (OctomapPipeline::mapLayers); any thread but the loop's.
using MapLayersSource = std::function<std::vector<obstacles::MapLayer>()>;

class VisualPublisher final : public VisualOutput {
 public:
  /// Builds the frames and the URDF (throws std::runtime_error naming what is wrong, at start-up).
  VisualPublisher(VisualWriters writers, const core::SceneFile& scene, const core::SceneModel& model,
                  VisualSettings settings, MapLayersSource map_layers);
  ~VisualPublisher() override;
  VisualPublisher(const VisualPublisher&) = delete;
  VisualPublisher& operator=(const VisualPublisher&) = delete;

  /// Publishes /robot_description and /tf_static, then starts the thread (it waits for attachLoop()).
  void start() override;
  void attachLoop(ControlLoop* loop) override;
  void stop() override;

  /// One /tf and /cdik/markers from the loop's latest visual snapshot (the thread calls it; tests may).
  /// False when the loop has left none yet.
  bool publishOnce(bool with_map);

  const visual::SceneFrames& frames() const { return frames_; }

 private:
  void run();
  void writeMarkers();

  VisualWriters writers_;
  const core::SceneFile& scene_;
  const core::SceneModel& model_;
  VisualSettings settings_;
  MapLayersSource map_layers_;
  visual::SceneFrames frames_;
  std::string robot_description_;

  std::atomic<ControlLoop*> loop_{nullptr};
  std::vector<visual::FrameTransform> moving_;
  tf2_msgs::msg::dds_::TFMessage_ tf_;
  visualization_msgs::msg::dds_::MarkerArray_ markers_;
  visualization_msgs_humble::msg::dds_::MarkerArray_ humble_markers_;
  std::vector<const void*> drawn_maps_;  ///< the box fields drawn last (mapIdentity)
  std::int64_t map_drawn_ns_ = 0;        ///< monotonic ns of the last obstacle and map markers

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

/// The node's factory (NodeOptions::visual_output): the writers by the config's visual.* profiles, Marker in
/// Humble's layout when node.ros_distro is humble (else Iron's and Jazzy's), the maps from an OctomapPipeline.
VisualOutputFactory visualOutputFactory();

}  // namespace cdik::node
