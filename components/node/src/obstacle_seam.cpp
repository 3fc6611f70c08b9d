#include "cdik/node/obstacle_seam.hpp"

namespace cdik::node {

ObstacleAcceptance UnbuiltObstaclePipeline::submit(ObstacleMapSample&& sample) {
  sample.data.clear();
  return {false, kReason};
}

std::unique_ptr<ObstaclePipeline> makeUnbuiltObstaclePipeline(const ObstaclePipelineContext&) {
  return std::make_unique<UnbuiltObstaclePipeline>();
}

}  // namespace cdik::node
