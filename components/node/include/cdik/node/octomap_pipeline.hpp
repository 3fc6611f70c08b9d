#pragma once
// OctoMap ingestion behind the node's obstacle seam (obstacle_seam.hpp): an ObstaclePipeline over
// cdik::obstacles::ObstacleIngestor.
//   submit()  (the node's map intake thread): moves the sample's bytes into an OctomapMessage and queues it;
//             a newer map replaces one the worker has not started. Never decodes.
//   worker    (the ingestor's thread): checks, decodes, crops to the robots' reach, merges, builds the
//             snapshot; a refused map (IngestEvent) goes to the node's RejectionReporter (/cdik/status) with
//             its reason and size, the previous map staying in force.
//   acquire() (the loop, once per cycle): the ingestor's wait-free handoff (two atomic exchanges, no lock,
//             no allocation, no free), translated to an ObstacleView.
// Static maps: the scene file's `octomaps:` list (static_octomaps.hpp) is loaded when the pipeline is made
// (start-up; a bad file is a configuration error) and is part of every snapshot, also before any dynamic map.
// Staleness is only reported here (ObstacleView::stale, against the controller's obstacle_timeout); what the
// loop does about it is the node's obstacles.on_stale.

#include <cstddef>
#include <memory>
#include <string>

#include "cdik/node/obstacle_seam.hpp"
#include "cdik/obstacles/obstacle_ingestor.hpp"

namespace cdik::node {

struct OctomapPipelineOptions {
  obstacles::MapBuildOptions build;  ///< payload limit (bytes), occupancy threshold, box limit
  /// Maps are cropped to spheres about each chain's base holding its whole reach, grown by this (m); never
  /// less than twice clearance + detection_margin, so nothing the loop could reach is cropped away.
  double crop_margin = 0.15;
};

class OctomapPipeline final : public ObstaclePipeline {
 public:
  /// Loads the scene's static maps (throws NodeConfigError naming the file) and starts the worker.
  OctomapPipeline(const ObstaclePipelineContext& context, const OctomapPipelineOptions& options);

  ObstacleAcceptance submit(ObstacleMapSample&& sample) override;
  ObstacleView acquire(std::int64_t now_ns, double obstacle_timeout_s) noexcept override;

  /// Tests and tools: the ingestor (status(), waitUntilIdle()).
  const obstacles::ObstacleIngestor& ingestor() const { return *ingestor_; }
  std::size_t staticMapCount() const { return static_maps_; }
  /// Any thread but the loop's: the maps' layers as the loop will use them (the visual topics draw them).
  std::vector<obstacles::MapLayer> mapLayers() const { return ingestor_->latestLayers(); }

 private:
  void onEvent(const obstacles::IngestEvent& event);

  RejectionReporter* rejections_;
  std::size_t static_maps_ = 0;
  std::unique_ptr<obstacles::ObstacleIngestor> ingestor_;
};

/// The factory the node takes (NodeOptions::obstacle_pipeline).
ObstaclePipelineFactory octomapPipelineFactory(OctomapPipelineOptions options = {});

}  // namespace cdik::node
