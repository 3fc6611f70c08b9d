#include "cdik/obstacles/obstacle_snapshot.hpp"

#include <limits>

namespace cdik::obstacles {

ObstacleSnapshot::ObstacleSnapshot(std::vector<MapLayer> layers, const HitSelection& selection)
    : layers_(std::move(layers)), selection_(selection) {}

int ObstacleSnapshot::closestObstacles(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                                       const Eigen::Vector3d& p_SoCenter_S, double radius, double max_distance,
                                       core::ObstacleHit* hits, int max_hits, double& nearest_distance) const noexcept {
  HitSet set(hits, max_hits, selection_);
  double nearest = std::numeric_limits<double>::infinity();
  for (const MapLayer& layer : layers_) {
    if (!layer.field) continue;
    const BodyInMap body = BodyInMap::make(geometry, X_SG, p_SoCenter_S, radius, layer.field->X_MS());
    layer.field->query(body, max_distance, set, nearest);
  }
  nearest_distance = nearest;
  return set.count();
}

const MapLayer* ObstacleSnapshot::dynamicLayer() const {
  for (const MapLayer& layer : layers_) {
    if (!layer.is_static) return &layer;
  }
  return nullptr;
}

std::size_t ObstacleSnapshot::boxCount() const {
  std::size_t count = 0;
  for (const MapLayer& layer : layers_) count += layer.field ? layer.field->boxes().size() : 0;
  return count;
}

}  // namespace cdik::obstacles
