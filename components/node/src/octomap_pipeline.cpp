#include "cdik/node/octomap_pipeline.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cdik/core/scene_file.hpp"
#include "cdik/node/node_config.hpp"
#include "cdik/obstacles/scene_frames.hpp"
#include "cdik/obstacles/static_octomaps.hpp"

namespace cdik::node {
namespace {

std::chrono::steady_clock::time_point steadyAt(std::int64_t monotonic_ns) {
  // steady_clock is CLOCK_MONOTONIC on Linux, the clock of monotonicNs() and of the loop's now_ns.
  return std::chrono::steady_clock::time_point(std::chrono::nanoseconds(monotonic_ns));
}

/// The scene file's YAML text again (SceneFile keeps only what the core reads) and the folder its relative
/// paths are resolved against.
std::string sceneYaml(const core::SceneFile& scene, std::string& base_dir) {
  const std::string embedded = "embedded:";
  if (scene.source.rfind(embedded, 0) == 0) {
    base_dir.clear();
    return core::embeddedSceneYaml(scene.source.substr(embedded.size()));
  }
  std::ifstream in(scene.source);
  if (!in) throw NodeConfigError("scene " + scene.source + ": cannot be read again for its octomaps");
  std::stringstream text;
  text << in.rdbuf();
  base_dir = std::filesystem::path(scene.source).parent_path().string();
  return text.str();
}

}  // namespace

OctomapPipeline::OctomapPipeline(const ObstaclePipelineContext& context, const OctomapPipelineOptions& given)
    : rejections_(context.rejections) {
  OctomapPipelineOptions options = given;
  if (context.max_map_bytes > 0) options.build.max_payload_bytes = context.max_map_bytes;
  const core::SceneFile& scene = *context.scene;
  const core::SceneModel& model = *context.model;
  obstacles::MapContext map_context;
  std::vector<obstacles::MapLayer> static_layers;
  try {
    map_context.frames = obstacles::sceneFrameTable(scene, model);
    const double margin = std::max(options.crop_margin, 2.0 * (scene.config.clearance + scene.config.detection_margin));
    map_context.crop_S = obstacles::robotReachSpheres(model, margin);
    std::string base_dir;
    const std::string yaml = sceneYaml(scene, base_dir);
    const auto specs = obstacles::parseSceneOctomaps(yaml, scene.source, base_dir);
    static_layers = obstacles::loadStaticOctomaps(specs, scene.scene_frame, options.build, map_context);
  } catch (const NodeConfigError&) {
    throw;
  } catch (const std::exception& error) {
    throw NodeConfigError("scene " + scene.source + ": octomaps: " + error.what());
  }
  for (const obstacles::MapLayer& layer : static_layers) {
    spdlog::info("static OctoMap {}: {} boxes after crop and merge", layer.name, layer.field->boxes().size());
  }
  static_maps_ = static_layers.size();

  obstacles::IngestorOptions ingest;
  ingest.build = options.build;
  // The node's loop applies obstacles.on_stale itself (it sees `stale`); the ingestor only reports.
  ingest.stale_policy = obstacles::StaleMapPolicy::kKeepUsing;
  ingest.hold_until_first_map = false;
  ingest.on_event = [this](const obstacles::IngestEvent& event) { onEvent(event); };
  ingestor_ = std::make_unique<obstacles::ObstacleIngestor>(std::move(map_context), std::move(ingest),
                                                            std::move(static_layers));
}

ObstacleAcceptance OctomapPipeline::submit(ObstacleMapSample&& sample) {
  obstacles::OctomapMessage message;
  message.frame_id = std::move(sample.frame_id);
  message.binary = sample.binary;
  message.id = std::move(sample.id);
  message.resolution = sample.resolution;
  message.data = std::move(sample.data);
  message.received = steadyAt(sample.received_ns);
  message.stamp_ns = sample.stamp_ns;
  message.source = std::move(sample.topic);
  ingestor_->submit(std::move(message));
  return {true, ""};
}

ObstacleView OctomapPipeline::acquire(std::int64_t now_ns, double obstacle_timeout_s) noexcept {
  const obstacles::LoopObstacles got = ingestor_->acquire(steadyAt(now_ns), obstacle_timeout_s);
  ObstacleView view;
  view.source = got.source;
  view.version = got.sequence;
  view.map_age_s = std::isfinite(got.map_age) ? got.map_age : -1.0;
  view.stale = got.stale;
  view.hold = got.hold;
  view.stamp_ns = got.stamp_ns;
  return view;
}

void OctomapPipeline::onEvent(const obstacles::IngestEvent& event) {
  if (event.accepted) {
    spdlog::debug("obstacle map {}: {} bytes, {} occupied leaves in reach -> {} boxes in {:.2f} ms", event.sequence,
                  event.stats.payload_bytes, event.stats.occupied_leaves, event.stats.boxes, event.stats.total_ms);
    return;
  }
  if (rejections_ != nullptr) {
    // The topic of the refused map itself (with /octomap_binary and /octomap_full both on, not the newest one).
    rejections_->reportRejection(
        event.source.empty() ? std::string("octomap") : event.source,
        event.reason + " (" + std::to_string(event.stats.payload_bytes) + "-byte map; the previous map stays in use)");
  }
}

ObstaclePipelineFactory octomapPipelineFactory(OctomapPipelineOptions options) {
  return [options](const ObstaclePipelineContext& context) -> std::unique_ptr<ObstaclePipeline> {
    return std::make_unique<OctomapPipeline>(context, options);
  };
}

}  // namespace cdik::node
