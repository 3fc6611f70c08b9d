#pragma once
// Static maps: OctoMap files (.bt binary, .ot full) listed in the scene file, loaded once at start-up into map
// layers that are part of every snapshot. Start-up only: throws std::invalid_argument / std::runtime_error
// with a message naming the file and field.
//
// Scene file section (optional, top level):
//   octomaps:
//     - file: maps/cell.bt          # .bt or .ot; relative to the scene file's folder
//       frame: world                # a frame the scene knows (scene_frames.hpp); default: the scene frame
//       pose: {xyz: [x, y, z], rpy: [r, p, y]}  # X_FM, the octree's origin in that frame (m, rad); default 0
//       occupancy_threshold: 0.5    # in (0, 1); default 0.5

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "cdik/obstacles/map_builder.hpp"
#include "cdik/obstacles/obstacle_snapshot.hpp"

namespace cdik::obstacles {

struct StaticOctomapSpec {
  std::string file;   ///< resolved path
  std::string frame;  ///< empty: the scene frame
  Eigen::Isometry3d X_FM = Eigen::Isometry3d::Identity();
  double occupancy_threshold = 0.5;
};

/// Reads the optional `octomaps:` list of a scene file's YAML text (other top-level keys are ignored; unknown
/// keys inside an entry are errors). `base_dir` resolves relative file names.
std::vector<StaticOctomapSpec> parseSceneOctomaps(const std::string& yaml_text, const std::string& source,
                                                  const std::string& base_dir);

/// An OctoMap file as the message a publisher would send: the header (`# Octomap OcTree binary file` or
/// `# Octomap OcTree file`, then `id`, `size`, `res`, `data` lines) gives binary, id and resolution, the rest of
/// the file is the payload. Throws std::runtime_error when it cannot be read or has no valid header.
OctomapMessage readOctomapFile(const std::string& path);

/// Loads every spec into a static layer, through the same checks, crop and merge as dynamic maps.
/// `scene_frame`: the frame an empty spec.frame means.
std::vector<MapLayer> loadStaticOctomaps(const std::vector<StaticOctomapSpec>& specs, const std::string& scene_frame,
                                         const MapBuildOptions& options, const MapContext& context);

}  // namespace cdik::obstacles
