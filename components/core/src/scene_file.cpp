#include "cdik/core/scene_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cdik/core/embedded_description.hpp"

namespace cdik::core {
namespace {

/// Reads one YAML mapping with field paths in every message, and rejects keys it does not know.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string path, const std::string& source, std::set<std::string> known)
      : node_(node), path_(std::move(path)), source_(source), known_(std::move(known)) {
    if (!node_.IsMap()) fail(path_, "expected a mapping");
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (!known_.count(key)) {
        std::string allowed;
        for (const std::string& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
        fail(join(key), "unknown field (allowed: " + allowed + ")");
      }
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node node(const std::string& key) const { return node_[key]; }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::invalid_argument(source_ + ": " + field + ": " + what);
  }

  std::string text(const std::string& key, const std::string& fallback, bool required = false) const {
    if (!has(key)) {
      if (required) fail(join(key), "is required");
      return fallback;
    }
    if (!node_[key].IsScalar()) fail(join(key), "expected a string");
    return node_[key].as<std::string>();
  }

  double number(const std::string& key, double fallback, double min_value, double max_value) const {
    if (!has(key)) return fallback;
    const double value = scalar(node_[key], join(key));
    if (value < min_value || value > max_value) {
      std::ostringstream message;
      message << "value " << value << " is out of the allowed range [" << min_value << ", " << max_value << "]";
      fail(join(key), message.str());
    }
    return value;
  }

  bool flag(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(key), "expected true or false, got '" + node_[key].as<std::string>() + "'");
    }
  }

  std::vector<double> numbers(const std::string& key, std::size_t expected_count) const {
    std::vector<double> values;
    if (!has(key)) return values;
    const YAML::Node list = node_[key];
    if (!list.IsSequence()) fail(join(key), "expected a list of numbers");
    for (std::size_t i = 0; i < list.size(); ++i)
      values.push_back(scalar(list[i], join(key) + "[" + std::to_string(i) + "]"));
    if (expected_count != 0 && values.size() != expected_count) {
      fail(join(key), "expected " + std::to_string(expected_count) + " numbers, got " + std::to_string(values.size()));
    }
    return values;
  }

  const std::string& source() const { return source_; }

 private:
  double scalar(const YAML::Node& value_node, const std::string& field) const {
    if (!value_node.IsScalar()) fail(field, "expected a number");
    double value = 0.0;
    try {
      value = value_node.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got '" + value_node.as<std::string>() + "'");
    }
    if (!std::isfinite(value)) fail(field, "expected a finite number");
    return value;
  }

  YAML::Node node_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> known_;
};

/// {xyz: [x, y, z] (m), rpy: [roll, pitch, yaw] (rad, fixed-axis X-Y-Z as in URDF)}.
Eigen::Isometry3d readPose(const YAML::Node& node, const std::string& path, const std::string& source) {
  const Fields fields(node, path, source, {"xyz", "rpy"});
  std::vector<double> xyz = fields.numbers("xyz", 3);
  std::vector<double> rpy = fields.numbers("rpy", 3);
  if (xyz.empty()) xyz = {0, 0, 0};
  if (rpy.empty()) rpy = {0, 0, 0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  return X;
}

std::string resolvePath(const std::string& path, const std::string& base_dir) {
  if (path.rfind("package://", 0) == 0 || path.rfind("file://", 0) == 0) return path;
  const std::filesystem::path p(path);
  return p.is_relative() && !base_dir.empty() ? (std::filesystem::path(base_dir) / p).string() : path;
}

/// One of box: [x, y, z] | sphere: r | cylinder: {radius, length} | mesh: uri (+ scale, convex).
ShapeSpec readShape(const Fields& fields, const std::string& base_dir) {
  ShapeSpec shape;
  int kinds = 0;
  if (fields.has("box")) {
    ++kinds;
    shape.type = ShapeSpec::Type::kBox;
    const std::vector<double> size = fields.numbers("box", 3);
    shape.box_size = Eigen::Vector3d(size[0], size[1], size[2]);
    if (!(shape.box_size.minCoeff() > 0.0)) fields.fail(fields.join("box"), "edge lengths must be > 0 m");
  }
  if (fields.has("sphere")) {
    ++kinds;
    shape.type = ShapeSpec::Type::kSphere;
    shape.radius = fields.number("sphere", 0.0, 1e-6, 1e3);
  }
  if (fields.has("cylinder")) {
    ++kinds;
    shape.type = ShapeSpec::Type::kCylinder;
    const Fields cylinder(fields.node("cylinder"), fields.join("cylinder"), fields.source(), {"radius", "length"});
    shape.radius = cylinder.number("radius", 0.0, 1e-6, 1e3);
    shape.length = cylinder.number("length", 0.0, 1e-6, 1e3);
    if (!(shape.radius > 0.0) || !(shape.length > 0.0))
      fields.fail(fields.join("cylinder"), "radius and length are required");
  }
  if (fields.has("mesh")) {
    ++kinds;
    shape.type = ShapeSpec::Type::kMesh;
    shape.mesh_uri = resolvePath(fields.text("mesh", ""), base_dir);
    const std::vector<double> scale = fields.numbers("scale", 3);
    if (!scale.empty()) shape.mesh_scale = Eigen::Vector3d(scale[0], scale[1], scale[2]);
    shape.convex_hull = fields.flag("convex", false);
  }
  if (kinds != 1) fields.fail(fields.join("shape"), "give exactly one of box, sphere, cylinder, mesh");
  return shape;
}

ChainSpec readRobot(const YAML::Node& node, const std::string& path, const std::string& source,
                    const std::string& base_dir, std::vector<double>& initial_q) {
  const Fields fields(node, path, source,
                      {"name", "urdf", "meshes", "base", "base_link", "tool_link", "tool_offset", "default_posture",
                       "initial_q", "acceleration_limit", "max_hull_vertices"});
  ChainSpec chain;
  chain.name = fields.text("name", "", true);
  const std::string urdf = fields.text("urdf", "", true);
  const std::string embedded_prefix = "embedded:";
  if (urdf.rfind(embedded_prefix, 0) == 0) {
    const std::string robot = urdf.substr(embedded_prefix.size());
    const std::vector<std::string> known = embeddedRobotNames();
    if (std::find(known.begin(), known.end(), robot) == known.end()) {
      fields.fail(fields.join("urdf"), "no embedded robot '" + robot + "' (known: ur10e, ur5)");
    }
    const std::string meshes = fields.text("meshes", "package://cdik_description/meshes/" + robot + "/collision/");
    chain.urdf_xml = embeddedRobotUrdf(robot, meshes);
  } else {
    if (fields.has("meshes")) fields.fail(fields.join("meshes"), "only applies to embedded robots");
    const std::string file = resolvePath(urdf, base_dir);
    std::ifstream in(file);
    if (!in) fields.fail(fields.join("urdf"), "cannot read '" + file + "'");
    std::stringstream text;
    text << in.rdbuf();
    chain.urdf_xml = text.str();
    chain.urdf_base_dir = std::filesystem::path(file).parent_path().string();
  }
  if (fields.has("base")) chain.X_SB = readPose(fields.node("base"), fields.join("base"), source);
  chain.base_link = fields.text("base_link", "");
  chain.tool_link = fields.text("tool_link", "", true);
  if (fields.has("tool_offset"))
    chain.X_LT_offset = readPose(fields.node("tool_offset"), fields.join("tool_offset"), source);
  chain.default_posture = fields.numbers("default_posture", 0);
  initial_q = fields.numbers("initial_q", 0);
  chain.acceleration_limit = fields.number("acceleration_limit", chain.acceleration_limit, 1e-3, 1e4);
  chain.max_hull_vertices = static_cast<int>(fields.number("max_hull_vertices", chain.max_hull_vertices, 8, 4096));
  return chain;
}

}  // namespace

namespace {

SceneFile readScene(const YAML::Node& root, const std::string& source, const std::string& base_dir) {
  const Fields fields(
      root, "", source,
      {"extends", "scene_frame", "fixed_frames", "robots", "obstacles", "attached", "allowed_collisions",
       "self_collision", "chain_collision", "attachment_slots", "parameters", "octomaps"});
  // extends: another scene (embedded name or file) this one adds to: its robots, obstacles, attached shapes,
  // allowed pairs and frames come first, its flags and parameters are the defaults this file overrides.
  SceneFile scene;
  const bool extending = fields.has("extends");
  if (extending) {
    static thread_local int depth = 0;
    if (depth >= 8) fields.fail("extends", "more than 8 levels of extends (a cycle?)");
    const std::string base = fields.text("extends", "", true);
    const std::vector<std::string> embedded = embeddedSceneNames();
    const bool is_embedded =
        base.rfind("embedded:", 0) == 0 || std::find(embedded.begin(), embedded.end(), base) != embedded.end();
    ++depth;
    try {
      scene = loadSceneFile(is_embedded ? base : resolvePath(base, base_dir));
    } catch (...) {
      --depth;
      throw;
    }
    --depth;
  }
  scene.source = source;
  scene.scene_frame = fields.text("scene_frame", scene.scene_frame);
  if (fields.has("fixed_frames")) {
    const YAML::Node frames = fields.node("fixed_frames");
    if (!frames.IsMap()) fields.fail("fixed_frames", "expected a mapping of frame name to pose");
    for (const auto& entry : frames) {
      const std::string name = entry.first.as<std::string>();
      scene.fixed_frames[name] = readPose(entry.second, "fixed_frames." + name, source);
    }
  }
  const YAML::Node robots =
      fields.has("robots") || !extending ? fields.node("robots") : YAML::Node(YAML::NodeType::Sequence);
  if (!robots || !robots.IsSequence() || (robots.size() == 0 && !extending)) {
    fields.fail("robots", "expected a non-empty list");
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    std::vector<double> initial_q;
    ChainSpec chain = readRobot(robots[i], "robots[" + std::to_string(i) + "]", source, base_dir, initial_q);
    if (!initial_q.empty()) scene.initial_q[chain.name] = initial_q;
    scene.spec.chains.push_back(std::move(chain));
  }
  if (fields.has("obstacles")) {
    const YAML::Node obstacles = fields.node("obstacles");
    if (!obstacles.IsSequence()) fields.fail("obstacles", "expected a list");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const std::string path = "obstacles[" + std::to_string(i) + "]";
      const Fields obstacle(obstacles[i], path, source,
                            {"name", "box", "sphere", "cylinder", "mesh", "scale", "convex", "pose"});
      ObstacleSpec spec;
      spec.name = obstacle.text("name", "", true);
      spec.shape = readShape(obstacle, base_dir);
      if (obstacle.has("pose")) spec.X_SG = readPose(obstacle.node("pose"), obstacle.join("pose"), source);
      scene.spec.obstacles.push_back(spec);
    }
  }
  if (fields.has("attached")) {
    const YAML::Node attached = fields.node("attached");
    if (!attached.IsSequence()) fields.fail("attached", "expected a list");
    for (std::size_t i = 0; i < attached.size(); ++i) {
      const std::string path = "attached[" + std::to_string(i) + "]";
      const Fields shape(attached[i], path, source,
                         {"name", "chain", "link", "box", "sphere", "cylinder", "mesh", "scale", "convex", "pose"});
      AttachedShapeSpec spec;
      spec.name = shape.text("name", "", true);
      spec.chain = shape.text("chain", "", true);
      spec.link = shape.text("link", "", true);
      spec.shape = readShape(shape, base_dir);
      if (shape.has("pose")) spec.X_LG = readPose(shape.node("pose"), shape.join("pose"), source);
      scene.spec.attached.push_back(spec);
    }
  }
  if (fields.has("allowed_collisions")) {
    const YAML::Node pairs = fields.node("allowed_collisions");
    if (!pairs.IsSequence()) fields.fail("allowed_collisions", "expected a list of [body, body] pairs");
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (!pairs[i].IsSequence() || pairs[i].size() != 2) {
        fields.fail("allowed_collisions[" + std::to_string(i) + "]", "expected [body, body]");
      }
      scene.spec.allowed_collisions.emplace_back(pairs[i][0].as<std::string>(), pairs[i][1].as<std::string>());
    }
  }
  scene.spec.self_collision = fields.flag("self_collision", scene.spec.self_collision);
  scene.spec.chain_collision = fields.flag("chain_collision", scene.spec.chain_collision);
  scene.spec.attachment_slots = static_cast<int>(fields.number("attachment_slots", scene.spec.attachment_slots, 0, 8));
  if (fields.has("parameters")) {
    std::set<std::string> known;
    for (const ParameterSpec& spec : controllerParameterSpecs()) known.insert(spec.name);
    const Fields parameters(fields.node("parameters"), "parameters", source, known);
    for (const ParameterSpec& spec : controllerParameterSpecs()) {
      if (!parameters.has(spec.name)) continue;
      const double value =
          parameters.number(spec.name, 0.0, -std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
      const std::string problem = checkParameterValue(spec, value);
      if (!problem.empty()) parameters.fail(parameters.join(spec.name), problem);
      setParameterValue(scene.config, spec, value);
    }
  }
  scene.config.validate();
  return scene;
}

}  // namespace

SceneFile parseSceneYaml(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw std::invalid_argument(source + ": not valid YAML: " + error.what());
  }
  try {
    return readScene(root, source, base_dir);
  } catch (const YAML::Exception& error) {
    // A value of the wrong kind where yaml-cpp converts it (a list as a mapping key, a mapping as a body name):
    // the documented error type, not yaml-cpp's.
    throw std::invalid_argument(source + ": " + error.what());
  }
}

SceneFile loadSceneFile(const std::string& name_or_path) {
  const std::vector<std::string> embedded = embeddedSceneNames();
  const std::string name = name_or_path.rfind("embedded:", 0) == 0 ? name_or_path.substr(9) : name_or_path;
  if (std::find(embedded.begin(), embedded.end(), name) != embedded.end()) {
    return parseSceneYaml(embeddedSceneYaml(name), "embedded:" + name, "");
  }
  std::ifstream in(name_or_path);
  if (!in) {
    std::string known;
    for (const std::string& n : embedded) known += " " + n;
    throw std::invalid_argument("scene '" + name_or_path + "' is neither a readable file nor an embedded scene (" +
                                known + " )");
  }
  std::stringstream text;
  text << in.rdbuf();
  return parseSceneYaml(text.str(), name_or_path, std::filesystem::path(name_or_path).parent_path().string());
}

}  // namespace cdik::core
