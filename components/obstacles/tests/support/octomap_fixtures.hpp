#pragma once
// Test and benchmark helpers: synthetic octrees, their payloads as messages, and the shared geb079 map.

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cdik/obstacles/octomap_message.hpp"

namespace cdik::obstacles::testing {

/// ../shared, from the environment or the build's definition; nullopt when absent.
inline std::optional<std::filesystem::path> sharedDir() {
  const char* env = std::getenv("CDIK_SHARED_DIR");
  std::filesystem::path dir = env != nullptr ? env : "";
#ifdef CDIK_SHARED_DIR
  if (dir.empty()) dir = CDIK_SHARED_DIR;
#endif
  if (dir.empty() || !std::filesystem::is_directory(dir)) return std::nullopt;
  return dir;
}

inline std::optional<std::filesystem::path> geb079Path() {
  const auto dir = sharedDir();
  if (!dir) return std::nullopt;
  const auto path = *dir / "data" / "octomap" / "geb079.bt";
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path;
}

inline std::vector<std::int8_t> toBytes(const std::string& text) {
  return {text.begin(), text.end()};
}

/// The binary message octomap_msgs::binaryMapToMsg would make of `tree`.
inline OctomapMessage binaryMessage(const octomap::OcTree& tree, const std::string& frame = "world") {
  std::stringstream stream;
  tree.writeBinaryData(stream);
  OctomapMessage message;
  message.frame_id = frame;
  message.binary = true;
  message.id = tree.getTreeType();
  message.resolution = tree.getResolution();
  message.data = toBytes(stream.str());
  return message;
}

/// The full message octomap_msgs::fullMapToMsg would make of `tree` (OcTree or ColorOcTree).
inline OctomapMessage fullMessage(const octomap::AbstractOcTree& tree, const std::string& frame = "world") {
  std::stringstream stream;
  tree.writeData(stream);
  OctomapMessage message;
  message.frame_id = frame;
  message.binary = false;
  message.id = tree.getTreeType();
  message.resolution = tree.getResolution();
  message.data = toBytes(stream.str());
  return message;
}

/// Sets every voxel whose centre is inside [min, max] (m) to `log_odds` (default: occupied, clamped), then
/// updates inner nodes and prunes, as a mapping server's tree would be.
inline void fillBox(octomap::OcTree& tree, const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                    std::optional<float> log_odds = std::nullopt) {
  const double res = tree.getResolution();
  const float value = log_odds.value_or(tree.getClampingThresMaxLog());
  std::array<std::vector<octomap::key_type>, 3> keys;
  for (int a = 0; a < 3; ++a) {
    for (long i = static_cast<long>(std::floor(min[a] / res)) - 1; i <= static_cast<long>(std::floor(max[a] / res)) + 1;
         ++i) {
      const double center = (static_cast<double>(i) + 0.5) * res;
      if (center >= min[a] && center <= max[a])
        keys[static_cast<std::size_t>(a)].push_back(static_cast<octomap::key_type>(i + 32768));
    }
  }
  for (auto kx : keys[0]) {
    for (auto ky : keys[1]) {
      for (auto kz : keys[2]) tree.setNodeValue(octomap::OcTreeKey(kx, ky, kz), value, true);
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
}

/// An OcTree of the solid box of centre c and size s (m), voxel edges on the box faces when they fall on the grid.
inline octomap::OcTree boxTree(double resolution, const Eigen::Vector3d& center, const Eigen::Vector3d& size) {
  octomap::OcTree tree(resolution);
  fillBox(tree, center - 0.5 * size, center + 0.5 * size);
  return tree;
}

}  // namespace cdik::obstacles::testing

namespace cdik::obstacles::testing {

/// Where the tests and benchmarks put geb079 around the ur10e_box robot (base at the scene origin on its
/// 0.8 m pedestal): the map's floor (z = -0.32 m in the map) on the scene's floor (z = -0.8 m), and the robot
/// at map point (12.5, 6.0), chosen by a scan of the map for a spot where the paper's circumnavigation passes
/// within 16 mm of real voxels without touching them.
inline Eigen::Isometry3d geb079Placement() {
  Eigen::Isometry3d X_SM = Eigen::Isometry3d::Identity();
  X_SM.translation() = Eigen::Vector3d(-12.5, -6.0, -0.48);
  return X_SM;
}

}  // namespace cdik::obstacles::testing
