#include "cdik/obstacles/map_builder.hpp"

#include <octomap/octomap_utils.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cdik/obstacles/octomap_decoder.hpp"
#include "cdik/obstacles/voxel_boxes.hpp"

namespace cdik::obstacles {
namespace {

using Clock = std::chrono::steady_clock;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Keeps the occupied leaves that touch a crop sphere; skips subtrees that touch none.
class CroppedLeafSink {
 public:
  CroppedLeafSink(double resolution, float occupied_log_odds, std::vector<CropSphere> spheres_M,
                  std::vector<KeyBox>& leaves)
      : resolution_(resolution), occupied_(occupied_log_odds), spheres_M_(std::move(spheres_M)), leaves_(leaves) {}

  bool wantsSubtree(const OctreeCube& cube) const { return touchesCrop(cube); }

  void leaf(const OctreeCube& cube, float log_odds) {
    if (!(log_odds >= occupied_) || !touchesCrop(cube)) return;
    const std::uint32_t size = cube.keySize();
    leaves_.push_back(KeyBox{cube.key_min, {cube.key_min[0] + size, cube.key_min[1] + size, cube.key_min[2] + size}});
  }

 private:
  bool touchesCrop(const OctreeCube& cube) const {
    if (spheres_M_.empty()) return true;
    const double edge = resolution_ * static_cast<double>(cube.keySize());
    const Eigen::Vector3d min(coordinate(cube.key_min[0]), coordinate(cube.key_min[1]), coordinate(cube.key_min[2]));
    for (const CropSphere& sphere : spheres_M_) {
      const Eigen::Vector3d nearest = sphere.center_S.cwiseMax(min).cwiseMin(min + Eigen::Vector3d::Constant(edge));
      if ((nearest - sphere.center_S).squaredNorm() <= sphere.radius * sphere.radius) return true;
    }
    return false;
  }
  double coordinate(std::uint32_t key) const {
    return resolution_ * static_cast<double>(static_cast<std::int64_t>(key) - kOctreeKeyOrigin);
  }

  double resolution_;
  float occupied_;
  std::vector<CropSphere> spheres_M_;  // center_S holds the centre in M here
  std::vector<KeyBox>& leaves_;
};

std::string checkOrigin(const OctomapMessage& message, Eigen::Isometry3d& X_FM) {
  const Eigen::Quaterniond& q = message.origin_orientation_F;
  if (!message.origin_position_F.allFinite() || !q.coeffs().allFinite()) return "the origin pose is not finite";
  if (std::abs(q.norm() - 1.0) > 1e-3) {
    std::ostringstream why;
    why << "the origin orientation is not a unit quaternion (norm " << q.norm() << ")";
    return why.str();
  }
  X_FM = Eigen::Isometry3d::Identity();
  X_FM.linear() = q.normalized().toRotationMatrix();
  X_FM.translation() = message.origin_position_F;
  return {};
}

}  // namespace

void MapBuildOptions::validate() const {
  if (!(occupancy_threshold > 0.0 && occupancy_threshold < 1.0)) {
    throw std::invalid_argument("occupancy_threshold must be in (0, 1), got " + std::to_string(occupancy_threshold));
  }
  if (max_payload_bytes == 0) throw std::invalid_argument("max_payload_bytes must be > 0");
  if (max_boxes == 0) throw std::invalid_argument("max_boxes must be > 0");
}

MapBuildResult buildObstacleMap(const OctomapMessage& message, const MapBuildOptions& options,
                                const MapContext& context) noexcept {
  const Clock::time_point start = Clock::now();
  MapBuildResult result;
  result.stats.payload_bytes = message.data.size();
  try {
    OctreeType type = OctreeType::kOcTree;
    result.error = checkOctomapFields(message.binary, message.id, message.resolution, message.data.size(),
                                      options.max_payload_bytes, type);
    if (!result.error.empty()) return result;
    const auto frame = context.frames.find(message.frame_id);
    if (frame == context.frames.end()) {
      std::string known;
      for (const auto& entry : context.frames) known += (known.empty() ? "" : ", ") + entry.first;
      result.error = "frame '" + message.frame_id + "' is not a frame of the scene (known: " + known + ")";
      return result;
    }
    Eigen::Isometry3d X_FM;
    result.error = checkOrigin(message, X_FM);
    if (!result.error.empty()) return result;
    result.X_SM = frame->second * X_FM;
    const Eigen::Isometry3d X_MS = result.X_SM.inverse();

    std::vector<CropSphere> spheres_M;
    for (const CropSphere& sphere : context.crop_S) spheres_M.push_back({X_MS * sphere.center_S, sphere.radius});
    std::vector<KeyBox> leaves;
    CroppedLeafSink sink(message.resolution, octomap::logodds(options.occupancy_threshold), std::move(spheres_M),
                         leaves);
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(message.data.data());
    const WalkOutcome outcome = walkOctomapPayload(
        bytes, message.data.size(), message.binary ? OctomapEncoding::kBinary : OctomapEncoding::kFull, type, sink);
    if (outcome.error != DecodeError::kNone) {
      std::ostringstream why;
      why << "payload of " << message.data.size() << " bytes: " << toString(outcome.error) << " (at byte "
          << outcome.error_offset << ")";
      result.error = why.str();
      return result;
    }
    result.stats.tree_leaves = outcome.leaves;
    result.stats.occupied_leaves = leaves.size();
    result.stats.decode_ms = millisecondsSince(start);

    const Clock::time_point merge_start = Clock::now();
    const std::vector<KeyBox> merged = mergeKeyBoxes(leaves);
    if (merged.size() > options.max_boxes) {
      result.error = std::to_string(merged.size()) + " merged boxes inside the robots' reach, over the limit of " +
                     std::to_string(options.max_boxes);
      return result;
    }
    std::vector<MapBox> boxes;
    boxes.reserve(merged.size());
    const double res = message.resolution;
    for (const KeyBox& box : merged) {
      MapBox map_box;
      for (int i = 0; i < 3; ++i) {
        const double low = res * static_cast<double>(static_cast<std::int64_t>(box.key_min[i]) - kOctreeKeyOrigin);
        const double high = res * static_cast<double>(static_cast<std::int64_t>(box.key_max[i]) - kOctreeKeyOrigin);
        map_box.center_M[i] = 0.5 * (low + high);
        map_box.half_M[i] = 0.5 * (high - low);
      }
      boxes.push_back(map_box);
    }
    result.stats.boxes = boxes.size();
    result.stats.merge_ms = millisecondsSince(merge_start);
    const Clock::time_point tree_start = Clock::now();
    result.field = std::make_shared<const BoxField>(std::move(boxes), result.X_SM, res);
    result.stats.tree_ms = millisecondsSince(tree_start);
  } catch (const std::exception& error) {
    // Allocation failure on a huge map, mostly: the map is rejected, the process goes on.
    result.field.reset();
    result.error = std::string("could not build the map: ") + error.what();
  }
  result.stats.total_ms = millisecondsSince(start);
  return result;
}

}  // namespace cdik::obstacles
