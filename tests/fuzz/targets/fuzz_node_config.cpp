// libFuzzer target of the node's config reader (parseNodeConfig, components/node/src/node_config.cpp, which
// loadNodeConfig runs on a file's text). Input: the YAML text. Relative paths resolve against the source tree's
// deploy/ folder, where the documented example lives. Asserts: no crash or undefined behaviour; the only error is a
// NodeConfigError whose message starts with the source name (any other exception type is a finding); an
// accepted config re-validates: written back as YAML (every field) it is accepted again and reads back the same.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "cdik/node/node_config.hpp"

namespace {

using namespace cdik::node;

constexpr const char* kSource = "fuzz.yaml";
const std::string kBaseDir = std::string(CDIK_SOURCE_DIR) + "/deploy";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "config finding: %s\n", what.c_str());
  std::abort();
}

/// Every field of `config` as config YAML (what a user would write to get exactly this config).
std::string writeConfig(const NodeConfig& c) {
  using YAML::BeginMap;
  using YAML::EndMap;
  using YAML::Key;
  using YAML::Value;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << BeginMap << Key << "scene" << Value << c.scene;
  out << Key << "node" << Value << BeginMap << Key << "name" << Value << c.node.name << Key << "namespace" << Value
      << c.node.ros_namespace << Key << "ros_distro" << Value << cdik::ros_dds::toString(c.node.ros_distro) << EndMap;
  out << Key << "dds" << Value << BeginMap << Key << "domain_id" << Value << c.dds.domain_id;
  if (!c.dds.qos_file.empty()) out << Key << "qos_file" << Value << c.dds.qos_file;
  out << Key << "participant_profile" << Value << c.dds.participant_profile << EndMap;
  out << Key << "topics" << Value << BeginMap << Key << "target_pose" << Value << c.topics.target_pose;
  out << Key << "chains" << Value << BeginMap;
  for (const auto& [chain, topic] : c.topics.target_pose_by_chain) {
    out << Key << chain << Value << BeginMap << Key << "target_pose" << Value << topic << EndMap;
  }
  out << EndMap << Key << "joint_states" << Value << c.topics.joint_states << Key << "joint_command" << Value
      << c.topics.joint_command << Key << "status" << Value << c.topics.status << Key << "octomap_binary" << Value
      << c.topics.octomap_binary << Key << "octomap_full" << Value << c.topics.octomap_full << Key
      << "octomap_full_enabled" << Value << c.topics.octomap_full_enabled << EndMap;
  out << Key << "qos" << Value << BeginMap << Key << "pose_reader" << Value << c.qos.pose_reader << Key
      << "pose_reader_any" << Value << c.qos.pose_reader_any << Key << "joint_states_reader" << Value
      << c.qos.joint_states_reader << Key << "obstacle_reader" << Value << c.qos.obstacle_reader << Key
      << "command_writer" << Value << c.qos.command_writer << Key << "controller_writer" << Value
      << c.qos.controller_writer << Key << "status_writer" << Value << c.qos.status_writer << Key
      << "deadline_allowance" << Value << c.qos.deadline_allowance << EndMap;
  out << Key << "loop" << Value << BeginMap << Key << "trigger" << Value << toString(c.loop.trigger) << Key
      << "sched_fifo" << Value << c.loop.sched_fifo << Key << "sched_priority" << Value << c.loop.sched_priority << Key
      << "cpu" << Value << c.loop.cpu << Key << "mlockall" << Value << c.loop.mlockall << Key << "dds_priority" << Value
      << c.loop.dds_priority << Key << "busy_wait" << Value << c.loop.busy_wait << EndMap;
  out << Key << "state" << Value << BeginMap << Key << "source" << Value << toString(c.state.source) << Key << "timeout"
      << Value << c.state.timeout << EndMap;
  out << Key << "startup" << Value << BeginMap << Key << "joint_states_wait" << Value << c.startup.joint_states_wait
      << Key << "ik_first_pose" << Value << c.startup.ik_first_pose << Key << "first_pose_wait" << Value
      << c.startup.first_pose_wait << Key << "first_poses_window" << Value << c.startup.first_poses_window << EndMap;
  out << Key << "input" << Value << BeginMap << Key << "max_pose_age" << Value << c.input.max_pose_age << Key
      << "quaternion_tolerance" << Value << c.input.quaternion_tolerance << EndMap;
  out << Key << "command" << Value << BeginMap << Key << "joint_name_prefix" << Value
      << toString(c.command.joint_name_prefix) << Key << "stamp" << Value << toString(c.command.stamp) << Key
      << "writer_thread" << Value << c.command.writer_thread << EndMap;
  out << Key << "controller_output" << Value << BeginMap << Key << "enabled" << Value << c.controller_output.enabled
      << Key << "topic" << Value << c.controller_output.topic << Key << "interface" << Value
      << toString(c.controller_output.interface) << EndMap;
  out << Key << "status" << Value << BeginMap << Key << "rate" << Value << c.status.rate << EndMap;
  out << Key << "security" << Value << BeginMap << Key << "enabled" << Value << c.security.enabled;
  if (!c.security.keystore.empty()) out << Key << "keystore" << Value << c.security.keystore;
  out << Key << "enclave" << Value << c.security.enclave << Key << "strategy" << Value
      << (c.security.enforce ? "enforce" : "permissive") << EndMap;
  out << Key << "visual" << Value << BeginMap << Key << "enabled" << Value << c.visual.enabled << Key << "rate" << Value
      << c.visual.rate << Key << "map_period" << Value << c.visual.map_period << Key << "max_map_boxes" << Value
      << c.visual.max_map_boxes;
  out << Key << "topics" << Value << BeginMap << Key << "robot_description" << Value << c.visual.robot_description_topic
      << Key << "markers" << Value << c.visual.markers_topic << Key << "tf" << Value << c.visual.tf_topic << Key
      << "tf_static" << Value << c.visual.tf_static_topic << EndMap;
  out << Key << "qos" << Value << BeginMap << Key << "robot_description_writer" << Value
      << c.visual.robot_description_writer << Key << "tf_writer" << Value << c.visual.tf_writer << Key
      << "tf_static_writer" << Value << c.visual.tf_static_writer << Key << "markers_writer" << Value
      << c.visual.markers_writer << EndMap << EndMap;
  out << Key << "obstacles" << Value << BeginMap << Key << "enabled" << Value << c.obstacles.enabled << Key
      << "on_stale" << Value << toString(c.obstacles.on_stale) << EndMap;
  out << Key << "logging" << Value << BeginMap << Key << "level" << Value << c.logging.level << Key << "timing_csv"
      << Value << c.logging.timing_csv << EndMap;
  out << Key << "parameters" << Value << BeginMap;
  for (const auto& [name, value] : c.parameters) out << Key << name << Value << value;
  out << EndMap << EndMap;
  if (!out.good()) return "";  // text yaml-cpp cannot write (its limit, not the reader's)
  return out.c_str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  NodeConfig config;
  try {
    config = parseNodeConfig(text, kSource, kBaseDir);
  } catch (const NodeConfigError& error) {
    if (std::string(error.what()).rfind(std::string(kSource) + ": ", 0) != 0) {
      finding(std::string("an error that does not name the source: ") + error.what());
    }
    return 0;
  } catch (const std::exception& error) {
    finding(std::string("an exception other than NodeConfigError: ") + error.what());
  }
  const std::string written = writeConfig(config);
  if (written.empty()) return 0;
  try {
    const NodeConfig again = parseNodeConfig(written, kSource, kBaseDir);
    const std::string rewritten = writeConfig(again);
    if (rewritten != written) finding("an accepted config reads back differently:\n" + written + "\n---\n" + rewritten);
  } catch (const std::exception& error) {
    finding("an accepted config, written back, is refused: " + std::string(error.what()) + "\n" + written);
  }
  return 0;
}
