#pragma once
// Scene files (YAML): robots, obstacles, attached shapes and the controller parameters. The format is
// documented in README.md ("Scene files"). Every field is validated; an error names the file, the field
// path (e.g. robots[0].base.xyz), the value and what is allowed.

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/scene_builder.hpp"

namespace cdik::core {

struct SceneFile {
  std::string source;                                     ///< the file path or "embedded:<name>"
  std::string scene_frame = "world";                      ///< name of the scene frame S
  std::map<std::string, Eigen::Isometry3d> fixed_frames;  ///< named frames F: X_SF
  SceneSpec spec;
  ControllerConfig config;
  std::map<std::string, std::vector<double>> initial_q;  ///< per chain, optional
};

/// Loads `name_or_path`: an embedded scene name (see embeddedSceneNames()) or a YAML file path.
SceneFile loadSceneFile(const std::string& name_or_path);

/// Parses scene YAML text; `source` is used in messages, `base_dir` resolves relative paths.
SceneFile parseSceneYaml(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

/// The scenes compiled into cdik: "ur10e_box" (the paper's simulation) and "bimanual_ur5".
std::vector<std::string> embeddedSceneNames();
std::string embeddedSceneYaml(const std::string& name);

}  // namespace cdik::core
