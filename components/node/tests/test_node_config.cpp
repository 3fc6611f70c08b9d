// The node config: defaults, the documented example, and that every kind of mistake is refused with a
// message naming the field, the value and what is allowed.
#include <gtest/gtest.h>

#include <string>

#include "cdik/node/node_config.hpp"

namespace cdik::node {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseNodeConfig(yaml, "test.yaml", ".");
  } catch (const NodeConfigError& error) {
    return error.what();
  }
  return "";
}

void expectError(const std::string& yaml, const std::vector<std::string>& fragments) {
  const std::string message = errorOf(yaml);
  ASSERT_FALSE(message.empty()) << "accepted:\n" << yaml;
  for (const std::string& fragment : fragments) {
    EXPECT_NE(message.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << message;
  }
}

TEST(NodeConfig, DefaultsAreTheDocumentedOnes) {
  const NodeConfig config = defaultNodeConfig();
  EXPECT_EQ(config.scene, "ur10e_box");
  EXPECT_EQ(config.loop.trigger, LoopTrigger::kTimer);
  EXPECT_EQ(config.state.source, StateSource::kInternal);
  EXPECT_DOUBLE_EQ(config.qos.deadline_allowance, 0.004);
  EXPECT_DOUBLE_EQ(config.status.rate, 25.0);
  EXPECT_EQ(targetPoseTopic(config, "arm"), "/arm/target_pose");
}

TEST(NodeConfig, EmptyFileGivesTheDefaults) {
  const NodeConfig config = parseNodeConfig("", "empty.yaml", ".");
  EXPECT_EQ(config.topics.joint_command, "/cdik/joint_command");
  EXPECT_EQ(config.source, "empty.yaml");
}

TEST(NodeConfig, TheDeployExampleLoadsAndMatchesTheDefaults) {
  const NodeConfig config = loadNodeConfig(std::string(CDIK_SOURCE_DIR) + "/deploy/cdik.yaml");
  const NodeConfig defaults = defaultNodeConfig();
  EXPECT_EQ(config.scene, defaults.scene);
  EXPECT_EQ(config.topics.status, defaults.topics.status);
  EXPECT_EQ(config.qos.pose_reader, defaults.qos.pose_reader);
  EXPECT_EQ(config.loop.trigger, defaults.loop.trigger);
  EXPECT_DOUBLE_EQ(config.input.max_pose_age, defaults.input.max_pose_age);
  EXPECT_DOUBLE_EQ(config.parameters.at("hold_timeout"), 0.012);
  // The demo's config draws the scene; the node's default does not.
  EXPECT_TRUE(config.visual.enabled);
  EXPECT_FALSE(defaults.visual.enabled);
  EXPECT_EQ(config.visual.markers_writer, defaults.visual.markers_writer);
}

TEST(NodeConfig, ReadsEveryKindOfField) {
  const NodeConfig config = parseNodeConfig(R"(
scene: bimanual_ur5
node: {name: cdik_two, namespace: /robots}
dds: {domain_id: 42, participant_profile: cdik_participant_shm}
topics:
  target_pose: /teleop/{chain}/pose
  chains: {left: {target_pose: /left_hand}}
  octomap_full_enabled: true
loop: {trigger: pose, sched_fifo: true, sched_priority: 90, cpu: 1, mlockall: true, busy_wait: 0.0003}
state: {source: joint_states, timeout: 0.05}
startup: {joint_states_wait: 1.5, ik_first_pose: false, first_pose_wait: 0, first_poses_window: 1.5}
input: {max_pose_age: 0, quaternion_tolerance: 0.01}
command: {joint_name_prefix: chain, stamp: target}
controller_output: {enabled: true, topic: /fvc/commands, interface: velocity}
status: {rate: 10}
security: {enabled: true, keystore: keys, enclave: /robots/cdik, strategy: permissive}
visual: {enabled: true, rate: 15, map_period: 5, max_map_boxes: 100, topics: {markers: /view/markers},
         qos: {tf_writer: my_tf}}
obstacles: {enabled: false, on_stale: hold}
logging: {level: debug, timing_csv: /tmp/t.csv}
parameters: {clearance: 0.02, pgs_max_iterations: 50}
)",
                                            "full.yaml", ".");
  EXPECT_EQ(config.scene, "bimanual_ur5");
  EXPECT_EQ(config.node.name, "cdik_two");
  EXPECT_EQ(config.dds.domain_id, 42);
  EXPECT_EQ(targetPoseTopic(config, "left"), "/left_hand");
  EXPECT_EQ(targetPoseTopic(config, "right"), "/teleop/right/pose");
  EXPECT_TRUE(config.topics.octomap_full_enabled);
  EXPECT_EQ(config.loop.trigger, LoopTrigger::kPose);
  EXPECT_EQ(config.loop.sched_priority, 90);
  EXPECT_DOUBLE_EQ(config.loop.busy_wait, 0.0003);
  EXPECT_EQ(config.state.source, StateSource::kJointStates);
  EXPECT_FALSE(config.startup.ik_first_pose);
  EXPECT_DOUBLE_EQ(config.startup.first_poses_window, 1.5);
  EXPECT_EQ(config.command.joint_name_prefix, JointNamePrefix::kChain);
  EXPECT_EQ(config.command.stamp, CommandStamp::kTarget);
  EXPECT_EQ(config.controller_output.interface, ControllerInterface::kVelocity);
  EXPECT_EQ(config.obstacles.on_stale, StaleMapPolicy::kHold);
  EXPECT_TRUE(config.security.enabled);
  EXPECT_EQ(config.security.keystore, "./keys");
  EXPECT_EQ(config.security.enclave, "/robots/cdik");
  EXPECT_FALSE(config.security.enforce);
  EXPECT_TRUE(config.visual.enabled);
  EXPECT_DOUBLE_EQ(config.visual.rate, 15.0);
  EXPECT_DOUBLE_EQ(config.visual.map_period, 5.0);
  EXPECT_EQ(config.visual.max_map_boxes, 100);
  EXPECT_EQ(config.visual.markers_topic, "/view/markers");
  EXPECT_EQ(config.visual.tf_topic, "/tf");
  EXPECT_EQ(config.visual.tf_writer, "my_tf");
  EXPECT_EQ(config.logging.level, "debug");
  EXPECT_DOUBLE_EQ(config.parameters.at("clearance"), 0.02);
  EXPECT_DOUBLE_EQ(config.parameters.at("pgs_max_iterations"), 50.0);
}

// Found by the config reader's fuzz target (tests/fuzz): a mapping as a top-level key escaped as YAML::Exception.
TEST(NodeConfig, AKeyThatIsNotTextIsAConfigError) {
  expectError("{loop: {trigger: pose}, {clearance: 0.02}: 1}\n", {"test.yaml"});
  expectError("? [a, b]\n: 1\n", {"test.yaml"});
}

TEST(NodeConfig, UnknownFieldsNameTheFieldAndWhatIsAllowed) {
  expectError("loop: {rate_hz: 3}\n", {"test.yaml", "loop.rate_hz", "unknown field", "trigger"});
  expectError("lop: {}\n", {"lop", "unknown field", "loop"});
}

TEST(NodeConfig, ChoicesNameTheValueAndTheAllowedOnes) {
  expectError("loop: {trigger: sometimes}\n", {"loop.trigger", "'sometimes'", "timer, pose"});
  expectError("state: {source: encoders}\n", {"state.source", "'encoders'", "internal, joint_states"});
  expectError("command: {joint_name_prefix: slash}\n", {"command.joint_name_prefix", "auto, none, chain"});
  expectError("obstacles: {on_stale: drop}\n", {"obstacles.on_stale", "'drop'", "keep, hold"});
  expectError("logging: {level: loud}\n", {"logging.level", "'loud'"});
  expectError("loop: {mlockall: maybe}\n", {"loop.mlockall", "'maybe'", "true, false"});
}

TEST(NodeConfig, NumbersNameTheValueAndTheRange) {
  expectError("status: {rate: 0}\n", {"status.rate", "0 is out of range", "(0, 1000] Hz"});
  expectError("dds: {domain_id: 300}\n", {"dds.domain_id", "300", "0..232"});
  expectError("qos: {deadline_allowance: 0.5}\n", {"qos.deadline_allowance", "0.5", "(0, 0.1] s"});
  expectError("loop: {sched_priority: 0}\n", {"loop.sched_priority", "1..99"});
  expectError("loop: {sched_fifo: true, sched_priority: 80, dds_priority: 80}\n", {"loop.dds_priority", "80", "0..79"});
  expectError("loop: {dds_priority: 70}\n", {"loop.dds_priority", "70", "0..0"});
  expectError("loop: {busy_wait: 0.01}\n", {"loop.busy_wait", "0.01", "[0, 0.002] s"});
  expectError("input: {max_pose_age: -1}\n", {"input.max_pose_age", "-1", "[0, 3600] s"});
  expectError("state: {timeout: fast}\n", {"state.timeout", "'fast'", "not a finite number"});
  expectError("dds: {domain_id: 1.5}\n", {"dds.domain_id", "'1.5'", "not an integer"});
  expectError("security: {enclave: cdik}\n", {"security.enclave", "'cdik'", "absolute"});
  expectError("security: {strategy: lax}\n", {"security.strategy", "'lax'", "enforce, permissive"});
  expectError("visual: {rate: 200}\n", {"visual.rate", "200", "(0, 125] Hz"});
  expectError("visual: {topics: {tf: tf}}\n", {"visual.topics.tf", "not absolute"});
  expectError("visual: {qos: {markers_writer: \"\"}}\n", {"visual.qos.markers_writer", "must name a profile"});
}

TEST(NodeConfig, TopicsMustBeAbsoluteRosNames) {
  expectError("topics: {joint_command: cdik/joint_command}\n", {"topics.joint_command", "not absolute"});
  expectError("topics: {status: /cdik//status}\n", {"topics.status", "empty token"});
  expectError("topics: {status: /cdik/stat-us}\n", {"topics.status", "character '-'"});
  expectError("topics: {target_pose: \"/{chain}/pose/\"}\n", {"topics.target_pose", "ends with '/'"});
  expectError("controller_output: {topic: /1controller/commands}\n", {"controller_output.topic", "digit"});
  EXPECT_EQ(checkRosTopicName("/a/b_c/d1"), "");
}

TEST(NodeConfig, ParametersAreCheckedAgainstTheControllerTable) {
  expectError("parameters: {clearance: -1}\n", {"parameters.clearance", "-1"});
  expectError("parameters: {clearence: 0.01}\n", {"parameters.clearence", "unknown controller parameter", "clearance"});
  expectError("parameters: {horizon: long}\n", {"parameters.horizon", "'long'", "not a finite number"});
}

TEST(NodeConfig, FilesMustExist) {
  expectError("scene: no_such_scene.yaml\n", {"scene", "no_such_scene.yaml", "ur10e_box"});
  expectError("dds: {qos_file: /nonexistent/qos.xml}\n", {"dds.qos_file", "/nonexistent/qos.xml"});
  expectError("node: {name: 9lives}\n", {"node.name", "'9lives'"});
}

TEST(NodeConfig, BadYamlIsAConfigError) {
  expectError("loop: {trigger: [\n", {"test.yaml", "not valid YAML"});
  expectError("- a\n- b\n", {"expected a mapping"});
  EXPECT_THROW(loadNodeConfig("/nonexistent/cdik.yaml"), NodeConfigError);
}

}  // namespace
}  // namespace cdik::node
