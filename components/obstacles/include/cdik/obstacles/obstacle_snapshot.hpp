#pragma once
// An immutable set of maps (static ones from the scene file and the latest dynamic one) that the loop queries
// through core::DynamicObstacleSource. Built on the worker, handed to the loop whole, freed on the worker.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cdik/core/dynamic_obstacles.hpp"
#include "cdik/obstacles/box_field.hpp"

namespace cdik::obstacles {

struct MapLayer {
  std::shared_ptr<const BoxField> field;
  std::string name;                                  ///< a static map's file, or the dynamic map's frame
  bool is_static = false;                            ///< static maps never go stale
  std::uint64_t sequence = 0;                        ///< dynamic maps: the ingestor's count of accepted maps
  std::chrono::steady_clock::time_point received{};  ///< when its message arrived
  std::int64_t stamp_ns = 0;                         ///< its message's header.stamp (realtime ns; 0: unknown)
};

class ObstacleSnapshot final : public core::DynamicObstacleSource {
 public:
  ObstacleSnapshot(std::vector<MapLayer> layers, const HitSelection& selection);

  /// See core::DynamicObstacleSource. Hits of every layer compete for the `max_hits` slots (the nearest
  /// distinct ones win); points and normals in S. Never allocates, locks or throws.
  int closestObstacles(const fcl::CollisionGeometryd& geometry, const fcl::Transform3d& X_SG,
                       const Eigen::Vector3d& p_SoCenter_S, double radius, double max_distance, core::ObstacleHit* hits,
                       int max_hits, double& nearest_distance) const noexcept override;

  const std::vector<MapLayer>& layers() const { return layers_; }
  /// The dynamic layer, or null when the snapshot holds static maps only.
  const MapLayer* dynamicLayer() const;
  std::size_t boxCount() const;

 private:
  std::vector<MapLayer> layers_;
  HitSelection selection_;
};

}  // namespace cdik::obstacles
