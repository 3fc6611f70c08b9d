#pragma once
// The seam between the node and its visual topics (visual_publisher.hpp, library cdik_node_visual): the node
// creates them through a factory when visual.enabled, as it does the obstacle pipeline, so that the node
// library depends neither on the visual library nor on components/obstacles.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <functional>
#include <memory>
#include <string>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "cdik/node/node_config.hpp"
#include "cdik/node/obstacle_seam.hpp"

namespace cdik::node {

class ControlLoop;

class VisualOutput {
 public:
  virtual ~VisualOutput() = default;
  /// Publishes what never changes (the URDF, the static frames) and starts the thread.
  virtual void start() = 0;
  /// The loop to draw from (before its thread starts).
  virtual void attachLoop(ControlLoop* loop) = 0;
  /// Joins the thread (before the DDS entities are deleted).
  virtual void stop() = 0;
};

struct VisualContext {
  const core::SceneFile* scene = nullptr;
  const core::SceneModel* model = nullptr;
  const NodeConfig* config = nullptr;
  ObstaclePipeline* obstacles = nullptr;
  /// Creates a writer among the node's entities (announced in its node graph); throws like the node's own.
  std::function<eprosima::fastdds::dds::DataWriter*(const std::string& topic, eprosima::fastdds::dds::TypeSupport& type,
                                                    const std::string& profile)>
      create_writer;
};

/// Throws NodeConfigError / std::runtime_error at start-up, naming what is wrong.
using VisualOutputFactory = std::function<std::unique_ptr<VisualOutput>(const VisualContext&)>;

}  // namespace cdik::node
