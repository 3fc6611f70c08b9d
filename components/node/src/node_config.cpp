#include "cdik/node/node_config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/ros_dds/names.hpp"
#include "cdik/ros_dds/node_graph.hpp"

namespace cdik::node {
namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

bool isAbsolutePath(const std::string& path) {
  return !path.empty() && path.front() == '/';
}

std::string resolveAgainst(const std::string& base_dir, const std::string& path) {
  if (isAbsolutePath(path) || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

bool fileExists(const std::string& path) {
  return std::ifstream(path).good();
}

/// One YAML mapping of the config with the keys it may hold. Every accessor validates and names the field.
class Section {
 public:
  Section(YAML::Node node, std::string path, std::string source, std::vector<std::string> allowed)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)), allowed_(std::move(allowed)) {
    if (!node_.IsDefined() || node_.IsNull()) return;
    if (!node_.IsMap()) fail("", "expected a mapping of fields (" + joinNames(allowed_) + ")");
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (std::find(allowed_.begin(), allowed_.end(), key) == allowed_.end()) {
        fail(key, "unknown field; allowed here: " + joinNames(allowed_));
      }
    }
  }

  bool has(const std::string& key) const { return isMap() && node_[key].IsDefined() && !node_[key].IsNull(); }

  std::string field(const std::string& key) const {
    if (key.empty()) return path_.empty() ? "(top level)" : path_;
    return path_.empty() ? key : path_ + "." + key;
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) const {
    throw NodeConfigError(source_ + ": " + field(key) + ": " + message);
  }

  std::string text(const std::string& key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    const YAML::Node value = node_[key];
    if (!value.IsScalar()) fail(key, "expected a text value");
    return value.as<std::string>();
  }

  bool boolean(const std::string& key, bool fallback) const {
    if (!has(key)) return fallback;
    const YAML::Node value = node_[key];
    bool result = false;
    if (!value.IsScalar() || !YAML::convert<bool>::decode(value, result)) {
      fail(key, "'" + scalarText(value) + "' is not allowed; allowed: true, false");
    }
    return result;
  }

  /// A number in [min, max] (or (min, max] when min_exclusive), in `unit`.
  double number(const std::string& key, double fallback, double min, double max, bool min_exclusive,
                const std::string& unit) const {
    if (!has(key)) return fallback;
    const YAML::Node value = node_[key];
    double result = 0.0;
    if (!value.IsScalar() || !YAML::convert<double>::decode(value, result) || !std::isfinite(result)) {
      fail(key, "'" + scalarText(value) + "' is not a finite number; allowed: " + range(min, max, min_exclusive, unit));
    }
    const bool below = min_exclusive ? result <= min : result < min;
    if (below || result > max) {
      fail(key, formatNumber(result) + " is out of range; allowed: " + range(min, max, min_exclusive, unit));
    }
    return result;
  }

  int integer(const std::string& key, int fallback, int min, int max) const {
    if (!has(key)) return fallback;
    const YAML::Node value = node_[key];
    long long result = 0;
    if (!value.IsScalar() || !YAML::convert<long long>::decode(value, result)) {
      fail(key, "'" + scalarText(value) + "' is not an integer; allowed: " + std::to_string(min) + ".." +
                    std::to_string(max));
    }
    if (result < min || result > max) {
      fail(key,
           std::to_string(result) + " is out of range; allowed: " + std::to_string(min) + ".." + std::to_string(max));
    }
    return static_cast<int>(result);
  }

  template <typename Enum>
  Enum choice(const std::string& key, Enum fallback, const std::vector<std::pair<std::string, Enum>>& choices) const {
    if (!has(key)) return fallback;
    const std::string value = text(key, "");
    std::vector<std::string> names;
    for (const auto& [name, option] : choices) {
      if (name == value) return option;
      names.push_back(name);
    }
    fail(key, "'" + value + "' is not allowed; allowed: " + joinNames(names));
  }

  std::string topic(const std::string& key, const std::string& fallback) const {
    const std::string value = text(key, fallback);
    const std::string why = checkRosTopicName(value);
    if (!why.empty()) fail(key, "'" + value + "' " + why);
    return value;
  }

  Section child(const std::string& key, std::vector<std::string> allowed) const {
    return Section(isMap() ? node_[key] : YAML::Node(), field(key), source_, std::move(allowed));
  }

  const YAML::Node& node() const { return node_; }
  bool isMap() const { return node_.IsDefined() && node_.IsMap(); }

 private:
  static std::string scalarText(const YAML::Node& value) {
    if (value.IsScalar()) return value.Scalar();
    if (value.IsSequence()) return "(a list)";
    if (value.IsMap()) return "(a mapping)";
    return "(empty)";
  }

  static std::string range(double min, double max, bool min_exclusive, const std::string& unit) {
    return (min_exclusive ? "(" : "[") + formatNumber(min) + ", " + formatNumber(max) + "]" +
           (unit.empty() ? "" : " " + unit);
  }

  YAML::Node node_;
  std::string path_;
  std::string source_;
  std::vector<std::string> allowed_;
};

void readConfig(const Section& root, const std::string& base_dir, NodeConfig& config) {
  if (root.has("scene")) {
    const std::string scene = root.text("scene", config.scene);
    const std::vector<std::string> embedded = core::embeddedSceneNames();
    if (std::find(embedded.begin(), embedded.end(), scene) != embedded.end()) {
      config.scene = scene;
    } else {
      config.scene = resolveAgainst(base_dir, scene);
      if (!fileExists(config.scene)) {
        root.fail("scene", "'" + scene + "' is neither an embedded scene (" + joinNames(embedded) +
                               ") nor a readable file (looked for " + config.scene + ")");
      }
    }
  }

  const Section node = root.child("node", {"name", "namespace", "ros_distro"});
  config.node.name = node.text("name", config.node.name);
  {
    const std::string& name = config.node.name;
    const bool valid = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_') &&
                       std::all_of(name.begin(), name.end(),
                                   [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    if (!valid) node.fail("name", "'" + name + "' is not a ROS node name; allowed: [A-Za-z_][A-Za-z0-9_]*");
  }
  config.node.ros_namespace = node.text("namespace", config.node.ros_namespace);
  if (config.node.ros_namespace != "/") {
    const std::string why = checkRosTopicName(config.node.ros_namespace);
    if (!why.empty()) node.fail("namespace", "'" + config.node.ros_namespace + "' " + why);
  }
  if (node.has("ros_distro")) {
    const std::string distro = node.text("ros_distro", "auto");
    try {
      config.node.ros_distro = ros_dds::parseRosDistro(distro);
    } catch (const std::invalid_argument& error) {
      node.fail("ros_distro", error.what());
    }
  }

  const Section dds = root.child("dds", {"domain_id", "qos_file", "participant_profile"});
  config.dds.domain_id = dds.integer("domain_id", config.dds.domain_id, 0, 232);
  if (dds.has("qos_file")) {
    const std::string file = dds.text("qos_file", "");
    config.dds.qos_file = resolveAgainst(base_dir, file);
    if (!fileExists(config.dds.qos_file)) {
      dds.fail("qos_file", "'" + file + "' is not a readable file (looked for " + config.dds.qos_file + ")");
    }
  }
  config.dds.participant_profile = dds.text("participant_profile", config.dds.participant_profile);
  if (config.dds.participant_profile.empty()) dds.fail("participant_profile", "must not be empty");

  const Section topics = root.child("topics", {"target_pose", "chains", "joint_states", "joint_command", "status",
                                               "octomap_binary", "octomap_full", "octomap_full_enabled"});
  if (topics.has("target_pose")) {
    const std::string pattern = topics.text("target_pose", "");
    std::string example = pattern;
    const std::size_t at = example.find("{chain}");
    if (at != std::string::npos) example.replace(at, 7, "chain");
    const std::string why = checkRosTopicName(example);
    if (!why.empty()) topics.fail("target_pose", "'" + pattern + "' " + why);
    config.topics.target_pose = pattern;
  }
  if (topics.has("chains")) {
    if (!topics.node()["chains"].IsMap()) topics.fail("chains", "expected a mapping of chain name to its topics");
    for (const auto& entry : topics.node()["chains"]) {
      const std::string chain = entry.first.as<std::string>();
      const Section chain_topics(entry.second, topics.field("chains") + "." + chain, config.source, {"target_pose"});
      if (chain_topics.has("target_pose")) {
        config.topics.target_pose_by_chain[chain] = chain_topics.topic("target_pose", "");
      }
    }
  }
  config.topics.joint_states = topics.topic("joint_states", config.topics.joint_states);
  config.topics.joint_command = topics.topic("joint_command", config.topics.joint_command);
  config.topics.status = topics.topic("status", config.topics.status);
  config.topics.octomap_binary = topics.topic("octomap_binary", config.topics.octomap_binary);
  config.topics.octomap_full = topics.topic("octomap_full", config.topics.octomap_full);
  config.topics.octomap_full_enabled = topics.boolean("octomap_full_enabled", config.topics.octomap_full_enabled);

  const Section qos = root.child("qos", {"pose_reader", "pose_reader_any", "joint_states_reader", "obstacle_reader",
                                         "command_writer", "controller_writer", "status_writer", "deadline_allowance"});
  for (auto [key, field] :
       std::vector<std::pair<const char*, std::string*>>{{"pose_reader", &config.qos.pose_reader},
                                                         {"joint_states_reader", &config.qos.joint_states_reader},
                                                         {"obstacle_reader", &config.qos.obstacle_reader},
                                                         {"command_writer", &config.qos.command_writer},
                                                         {"controller_writer", &config.qos.controller_writer},
                                                         {"status_writer", &config.qos.status_writer}}) {
    *field = qos.text(key, *field);
    if (field->empty()) qos.fail(key, "must name a profile of the QoS file");
  }
  // Empty turns the any-publisher pose reader off (then only publishers offering the deadline match).
  config.qos.pose_reader_any = qos.text("pose_reader_any", config.qos.pose_reader_any);
  config.qos.deadline_allowance = qos.number("deadline_allowance", config.qos.deadline_allowance, 0.0, 0.1, true, "s");

  const Section loop =
      root.child("loop", {"trigger", "sched_fifo", "sched_priority", "cpu", "mlockall", "dds_priority", "busy_wait"});
  config.loop.trigger = loop.choice<LoopTrigger>("trigger", config.loop.trigger,
                                                 {{"timer", LoopTrigger::kTimer}, {"pose", LoopTrigger::kPose}});
  config.loop.sched_fifo = loop.boolean("sched_fifo", config.loop.sched_fifo);
  config.loop.sched_priority = loop.integer("sched_priority", config.loop.sched_priority, 1, 99);
  config.loop.cpu = loop.integer("cpu", config.loop.cpu, -1, 1023);
  config.loop.mlockall = loop.boolean("mlockall", config.loop.mlockall);
  // FIFO DDS threads at or above the loop's priority (or beside a SCHED_OTHER loop) would preempt the loop.
  config.loop.dds_priority = loop.integer("dds_priority", config.loop.dds_priority, 0,
                                          config.loop.sched_fifo ? config.loop.sched_priority - 1 : 0);
  config.loop.busy_wait = loop.number("busy_wait", config.loop.busy_wait, 0.0, 0.002, false, "s");

  const Section state = root.child("state", {"source", "timeout"});
  config.state.source =
      state.choice<StateSource>("source", config.state.source,
                                {{"internal", StateSource::kInternal}, {"joint_states", StateSource::kJointStates}});
  config.state.timeout = state.number("timeout", config.state.timeout, 0.0, 10.0, true, "s");

  const Section startup =
      root.child("startup", {"joint_states_wait", "ik_first_pose", "first_pose_wait", "first_poses_window"});
  config.startup.joint_states_wait =
      startup.number("joint_states_wait", config.startup.joint_states_wait, 0.0, 600.0, false, "s");
  config.startup.ik_first_pose = startup.boolean("ik_first_pose", config.startup.ik_first_pose);
  config.startup.first_pose_wait =
      startup.number("first_pose_wait", config.startup.first_pose_wait, 0.0, 600.0, false, "s");
  config.startup.first_poses_window =
      startup.number("first_poses_window", config.startup.first_poses_window, 0.0, 30.0, false, "s");

  const Section input = root.child("input", {"max_pose_age", "quaternion_tolerance", "operator_handover"});
  config.input.max_pose_age = input.number("max_pose_age", config.input.max_pose_age, 0.0, 3600.0, false, "s");
  config.input.quaternion_tolerance =
      input.number("quaternion_tolerance", config.input.quaternion_tolerance, 0.0, 0.1, true, "");
  config.input.operator_handover =
      input.number("operator_handover", config.input.operator_handover, 0.0, 60.0, false, "s");

  const Section command = root.child("command", {"joint_name_prefix", "stamp", "writer_thread"});
  config.command.joint_name_prefix = command.choice<JointNamePrefix>(
      "joint_name_prefix", config.command.joint_name_prefix,
      {{"auto", JointNamePrefix::kAuto}, {"none", JointNamePrefix::kNone}, {"chain", JointNamePrefix::kChain}});
  config.command.stamp = command.choice<CommandStamp>(
      "stamp", config.command.stamp, {{"cycle", CommandStamp::kCycle}, {"target", CommandStamp::kTarget}});
  config.command.writer_thread = command.boolean("writer_thread", config.command.writer_thread);

  const Section controller = root.child("controller_output", {"enabled", "topic", "interface"});
  config.controller_output.enabled = controller.boolean("enabled", config.controller_output.enabled);
  config.controller_output.topic = controller.topic("topic", config.controller_output.topic);
  config.controller_output.interface = controller.choice<ControllerInterface>(
      "interface", config.controller_output.interface,
      {{"position", ControllerInterface::kPosition}, {"velocity", ControllerInterface::kVelocity}});

  const Section status = root.child("status", {"rate"});
  config.status.rate = status.number("rate", config.status.rate, 0.0, 1000.0, true, "Hz");

  const Section security = root.child("security", {"enabled", "keystore", "enclave", "strategy"});
  config.security.enabled = security.boolean("enabled", config.security.enabled);
  if (security.has("keystore")) {
    const std::string keystore = security.text("keystore", "");
    if (keystore.empty()) security.fail("keystore", "must not be empty (leave it out: ROS_SECURITY_KEYSTORE)");
    config.security.keystore = resolveAgainst(base_dir, keystore);
  }
  config.security.enclave = security.text("enclave", config.security.enclave);
  if (config.security.enclave.empty() || config.security.enclave.front() != '/') {
    security.fail("enclave", "'" + config.security.enclave + "' must be an absolute enclave name such as /cdik");
  }
  config.security.enforce =
      security.choice<bool>("strategy", config.security.enforce, {{"enforce", true}, {"permissive", false}});

  const Section visual = root.child("visual", {"enabled", "rate", "map_period", "max_map_boxes", "topics", "qos"});
  config.visual.enabled = visual.boolean("enabled", config.visual.enabled);
  config.visual.rate = visual.number("rate", config.visual.rate, 0.0, 125.0, true, "Hz");
  config.visual.map_period = visual.number("map_period", config.visual.map_period, 0.1, 3600.0, false, "s");
  config.visual.max_map_boxes = visual.integer("max_map_boxes", config.visual.max_map_boxes, 0, 1000000);
  if (visual.has("topics")) {
    const Section visual_topics(visual.node()["topics"], visual.field("topics"), config.source,
                                {"robot_description", "markers", "tf", "tf_static"});
    config.visual.robot_description_topic =
        visual_topics.topic("robot_description", config.visual.robot_description_topic);
    config.visual.markers_topic = visual_topics.topic("markers", config.visual.markers_topic);
    config.visual.tf_topic = visual_topics.topic("tf", config.visual.tf_topic);
    config.visual.tf_static_topic = visual_topics.topic("tf_static", config.visual.tf_static_topic);
  }
  if (visual.has("qos")) {
    const Section visual_qos(visual.node()["qos"], visual.field("qos"), config.source,
                             {"robot_description_writer", "tf_writer", "tf_static_writer", "markers_writer"});
    for (auto [key, field] : std::vector<std::pair<const char*, std::string*>>{
             {"robot_description_writer", &config.visual.robot_description_writer},
             {"tf_writer", &config.visual.tf_writer},
             {"tf_static_writer", &config.visual.tf_static_writer},
             {"markers_writer", &config.visual.markers_writer}}) {
      *field = visual_qos.text(key, *field);
      if (field->empty()) visual_qos.fail(key, "must name a profile of the QoS file");
    }
  }

  const Section obstacles = root.child("obstacles", {"enabled", "on_stale", "max_map_bytes"});
  config.obstacles.enabled = obstacles.boolean("enabled", config.obstacles.enabled);
  config.obstacles.on_stale = obstacles.choice<StaleMapPolicy>(
      "on_stale", config.obstacles.on_stale, {{"keep", StaleMapPolicy::kKeep}, {"hold", StaleMapPolicy::kHold}});
  config.obstacles.max_map_bytes = obstacles.integer("max_map_bytes", config.obstacles.max_map_bytes, 1 << 10, 1 << 30);

  const Section logging = root.child("logging", {"level", "timing_csv"});
  config.logging.level = logging.choice<std::string>("level", config.logging.level,
                                                     {{"trace", "trace"},
                                                      {"debug", "debug"},
                                                      {"info", "info"},
                                                      {"warn", "warn"},
                                                      {"error", "error"},
                                                      {"critical", "critical"},
                                                      {"off", "off"}});
  config.logging.timing_csv = logging.text("timing_csv", config.logging.timing_csv);

  if (root.has("parameters")) {
    const YAML::Node parameters = root.node()["parameters"];
    if (!parameters.IsMap()) root.fail("parameters", "expected a mapping of controller parameter name to value");
    std::vector<std::string> names;
    for (const core::ParameterSpec& spec : core::controllerParameterSpecs()) names.push_back(spec.name);
    for (const auto& entry : parameters) {
      const std::string name = entry.first.as<std::string>();
      const core::ParameterSpec* spec = core::findParameterSpec(name);
      const std::string field = "parameters." + name;
      if (spec == nullptr) {
        throw NodeConfigError(config.source + ": " + field +
                              ": unknown controller parameter; allowed: " + joinNames(names));
      }
      double value = 0.0;
      if (!entry.second.IsScalar() || !YAML::convert<double>::decode(entry.second, value) || !std::isfinite(value)) {
        throw NodeConfigError(config.source + ": " + field + ": '" +
                              (entry.second.IsScalar() ? entry.second.Scalar() : std::string("(not a scalar)")) +
                              "' is not a finite number");
      }
      const std::string why = core::checkParameterValue(*spec, value);
      if (!why.empty()) throw NodeConfigError(config.source + ": " + field + ": " + why);
      config.parameters[name] = value;
    }
  }
}

}  // namespace

NodeConfig defaultNodeConfig() {
  return NodeConfig{};
}

NodeConfig parseNodeConfig(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  NodeConfig config;
  config.source = source;
  YAML::Node document;
  try {
    document = YAML::Load(yaml_text);
  } catch (const YAML::Exception& error) {
    throw NodeConfigError(source + ": not valid YAML: " + error.what());
  }
  try {
    // Inside the try too: the top level's keys are converted to text here (a mapping as a key throws).
    const Section root(document, "", source,
                       {"scene", "node", "dds", "topics", "qos", "loop", "state", "startup", "input", "command",
                        "controller_output", "status", "security", "visual", "obstacles", "logging", "parameters"});
    readConfig(root, base_dir, config);
  } catch (const YAML::Exception& error) {
    throw NodeConfigError(source + ": " + error.what());
  }
  return config;
}

NodeConfig loadNodeConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw NodeConfigError(path + ": cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  const std::size_t slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return parseNodeConfig(text.str(), path, base_dir);
}

std::string targetPoseTopic(const NodeConfig& config, const std::string& chain) {
  const auto found = config.topics.target_pose_by_chain.find(chain);
  if (found != config.topics.target_pose_by_chain.end()) return found->second;
  std::string topic = config.topics.target_pose;
  for (std::size_t at = topic.find("{chain}"); at != std::string::npos; at = topic.find("{chain}")) {
    topic.replace(at, 7, chain);
  }
  return topic;
}

std::string checkRosTopicName(const std::string& name) {
  return ros_dds::whyNotAbsoluteName(name);
}

const char* toString(LoopTrigger trigger) {
  return trigger == LoopTrigger::kTimer ? "timer" : "pose";
}
const char* toString(StateSource source) {
  return source == StateSource::kInternal ? "internal" : "joint_states";
}
const char* toString(ControllerInterface interface) {
  return interface == ControllerInterface::kPosition ? "position" : "velocity";
}
const char* toString(JointNamePrefix prefix) {
  switch (prefix) {
    case JointNamePrefix::kAuto:
      return "auto";
    case JointNamePrefix::kNone:
      return "none";
    case JointNamePrefix::kChain:
      return "chain";
  }
  return "?";
}
const char* toString(StaleMapPolicy policy) {
  return policy == StaleMapPolicy::kKeep ? "keep" : "hold";
}
const char* toString(CommandStamp stamp) {
  return stamp == CommandStamp::kCycle ? "cycle" : "target";
}

}  // namespace cdik::node
