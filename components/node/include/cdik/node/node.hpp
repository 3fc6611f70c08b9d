#pragma once
// The cdik node: one Fast DDS participant around the motion core.
//
//   subscribes  /<chain>/target_pose  geometry_msgs/PoseStamped   (pose intake, listener -> slot -> loop)
//               /joint_states         sensor_msgs/JointState      (state.source: joint_states)
//               /octomap_binary (+ /octomap_full)  octomap_msgs/Octomap  (map intake thread -> ObstacleSink)
//   publishes   /cdik/joint_command   sensor_msgs/JointState      (the loop, every cycle)
//               /<controller>/commands std_msgs/Float64MultiArray (optional, the loop)
//               /cdik/status          cdik_msgs/Status            (status thread, RELIABLE, status.rate)
//
// Threads: the loop (optionally SCHED_FIFO), the status thread, the map intake thread, Fast DDS's own
// threads (whose receive threads run the pose and joint-state callbacks) and spdlog's writer.
//
// Seams for other components: requestConfig() (runtime parameters, any thread, adopted at the next cycle
// boundary); endpointGuids() (ros_discovery_info); participant() (to add services on the same participant);
// rejections() (their refusals on /cdik/status); NodeOptions::obstacle_pipeline (OctoMap ingestion,
// obstacle_seam.hpp).

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/node/node_config.hpp"
#include "cdik/node/obstacle_seam.hpp"
#include "cdik/node/visual_output.hpp"

namespace cdik::node {

struct NodeOptions {
  NodeConfig config;
  ObstaclePipelineFactory obstacle_pipeline;  ///< empty: UnbuiltObstaclePipeline (maps refused with a reason)
  VisualOutputFactory visual_output;          ///< empty: visual.enabled is refused (this build has no visual topics)
  /// Called from the status thread at status.rate while the loop is making cycles (the service watchdog); empty:
  /// nothing.
  std::function<void()> loop_alive;
};

/// The node's DDS endpoints, for ros_discovery_info (a Gid is the 12-byte prefix + 4-byte entity id).
struct EndpointGuids {
  eprosima::fastrtps::rtps::GUID_t participant;
  std::vector<eprosima::fastrtps::rtps::GUID_t> readers;
  std::vector<eprosima::fastrtps::rtps::GUID_t> writers;
};

class CdikNode {
 public:
  /// Loads the scene, applies the parameter overrides, checks the config against the scene, creates every
  /// DDS entity. Throws NodeConfigError for configuration mistakes, std::runtime_error for DDS failures.
  explicit CdikNode(NodeOptions options);
  ~CdikNode();
  CdikNode(const CdikNode&) = delete;
  CdikNode& operator=(const CdikNode&) = delete;

  /// Chooses the start state (startup_state.hpp; may wait for inputs), then starts the loop. False when
  /// `stop_requested` was set during start-up. Throws std::runtime_error when a real-time measure is refused.
  bool start(const std::atomic<bool>& stop_requested);

  /// Stops the loop (final zero-velocity command), publishes the final STOPPED status, tears DDS down.
  /// Idempotent; the destructor calls it.
  void stop();

  /// Any thread: a new controller config, adopted at the next cycle boundary. Empty when accepted, else why not.
  std::string requestConfig(const core::ControllerConfig& config);
  core::ControllerConfig currentConfig() const;

  EndpointGuids endpointGuids() const;
  eprosima::fastdds::dds::DomainParticipant* participant() const;
  /// Where other components report refused inputs (e.g. a refused parameter set): shown as the status's
  /// last rejected input and counted. Thread-safe.
  RejectionReporter& rejections();

  const NodeConfig& config() const;
  const core::SceneFile& scene() const;
  const core::SceneModel& model() const;
  const std::vector<std::string>& jointNames() const;
  /// Cycles run so far.
  std::uint64_t cycles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cdik::node
