#include "cdik/obstacles/static_octomaps.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace cdik::obstacles {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& field, const std::string& what) {
  throw std::invalid_argument(source + ": " + field + ": " + what);
}

double readNumber(const YAML::Node& node, const std::string& source, const std::string& field) {
  double value = 0.0;
  try {
    if (!node.IsScalar()) fail(source, field, "expected a number");
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, field, "expected a number, got '" + node.as<std::string>("?") + "'");
  }
  if (!std::isfinite(value)) fail(source, field, "expected a finite number");
  return value;
}

Eigen::Vector3d readTriple(const YAML::Node& node, const std::string& source, const std::string& field) {
  if (!node.IsSequence() || node.size() != 3) fail(source, field, "expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i)
    v[static_cast<int>(i)] = readNumber(node[i], source, field + "[" + std::to_string(i) + "]");
  return v;
}

/// {xyz: [m], rpy: [rad, fixed-axis X-Y-Z as in URDF]}, as the scene file's poses.
Eigen::Isometry3d readPose(const YAML::Node& node, const std::string& source, const std::string& field) {
  if (!node.IsMap()) fail(source, field, "expected a mapping {xyz, rpy}");
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key == "xyz") {
      xyz = readTriple(entry.second, source, field + ".xyz");
    } else if (key == "rpy") {
      rpy = readTriple(entry.second, source, field + ".rpy");
    } else {
      fail(source, field + "." + key, "unknown field (allowed: rpy, xyz)");
    }
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

}  // namespace

std::vector<StaticOctomapSpec> parseSceneOctomaps(const std::string& yaml_text, const std::string& source,
                                                  const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(source + ": not valid YAML: " + error.what());
  }
  std::vector<StaticOctomapSpec> specs;
  if (!root.IsMap() || !root["octomaps"]) return specs;
  const YAML::Node list = root["octomaps"];
  if (!list.IsSequence()) fail(source, "octomaps", "expected a list");
  const std::set<std::string> known = {"file", "frame", "pose", "occupancy_threshold"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "octomaps[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    if (!entry.IsMap()) fail(source, path, "expected a mapping");
    for (const auto& field : entry) {
      const std::string key = field.first.as<std::string>();
      if (!known.count(key))
        fail(source, path + "." + key, "unknown field (allowed: file, frame, occupancy_threshold, pose)");
    }
    StaticOctomapSpec spec;
    if (!entry["file"] || !entry["file"].IsScalar()) fail(source, path + ".file", "is required");
    const std::filesystem::path file(entry["file"].as<std::string>());
    spec.file =
        file.is_relative() && !base_dir.empty() ? (std::filesystem::path(base_dir) / file).string() : file.string();
    const std::string extension = file.extension().string();
    if (extension != ".bt" && extension != ".ot") {
      fail(source, path + ".file", "expected a .bt or .ot file, got '" + file.string() + "'");
    }
    if (entry["frame"]) {
      if (!entry["frame"].IsScalar()) fail(source, path + ".frame", "expected a frame name");
      spec.frame = entry["frame"].as<std::string>();
    }
    if (entry["pose"]) spec.X_FM = readPose(entry["pose"], source, path + ".pose");
    if (entry["occupancy_threshold"]) {
      spec.occupancy_threshold = readNumber(entry["occupancy_threshold"], source, path + ".occupancy_threshold");
      if (!(spec.occupancy_threshold > 0.0 && spec.occupancy_threshold < 1.0)) {
        fail(source, path + ".occupancy_threshold",
             "value " + std::to_string(spec.occupancy_threshold) + " is out of the allowed range (0, 1)");
      }
    }
    specs.push_back(spec);
  }
  return specs;
}

std::vector<MapLayer> loadStaticOctomaps(const std::vector<StaticOctomapSpec>& specs, const std::string& scene_frame,
                                         const MapBuildOptions& options, const MapContext& context) {
  std::vector<MapLayer> layers;
  for (const StaticOctomapSpec& spec : specs) {
    OctomapMessage message = readOctomapFile(spec.file);
    message.frame_id = spec.frame.empty() ? scene_frame : spec.frame;
    message.origin_position_F = spec.X_FM.translation();
    message.origin_orientation_F = Eigen::Quaterniond(spec.X_FM.linear());
    MapBuildOptions map_options = options;
    map_options.occupancy_threshold = spec.occupancy_threshold;
    const MapBuildResult built = buildObstacleMap(message, map_options, context);
    if (!built.field) throw std::runtime_error(spec.file + ": " + built.error);
    MapLayer layer;
    layer.field = built.field;
    layer.name = spec.file;
    layer.is_static = true;
    layers.push_back(std::move(layer));
  }
  return layers;
}

}  // namespace cdik::obstacles
