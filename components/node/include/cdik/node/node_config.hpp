#pragma once
// The node's configuration file (deploy/cdik.yaml is the documented example): the scene, the DDS set-up
// (domain, QoS file and profile names), topics per chain, the loop, the state source, start-up, input
// checks, the command outputs, status, obstacles, logging and overrides of the controller parameters.
// Every field is validated at load time; an error names the file, the field path, the value and what is
// allowed. Checks that need the scene (chain names, parameter consistency) are in node.cpp.

#include <map>
#include <stdexcept>
#include <string>

#include "cdik/ros_dds/node_graph.hpp"

namespace cdik::node {

/// A configuration error: the message names the source, the field, the value and the allowed range.
class NodeConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LoopTrigger {
  kTimer,  ///< a cycle every loop period by absolute-time clock_nanosleep
  kPose,   ///< a cycle on each arriving operator pose; the timer is the watchdog
};

enum class StateSource {
  kInternal,     ///< the node integrates its own commands (simulation, position-controlled robots)
  kJointStates,  ///< the measured state from /joint_states
};

enum class ControllerInterface { kPosition, kVelocity };

/// How the joint names of /cdik/joint_command (and the ones expected on /joint_states) are formed.
enum class JointNamePrefix {
  kAuto,   ///< URDF names with one chain; "<chain>_<joint>" with several (ROS tf_prefix style)
  kNone,   ///< URDF names (must be unique over the scene)
  kChain,  ///< always "<chain>_<joint>"
};

/// What the loop does when the obstacle map in use is older than the controller's obstacle_timeout.
enum class StaleMapPolicy {
  kKeep,  ///< keep avoiding the last map (and say so in the status and the log)
  kHold,  ///< hold (decelerate to rest, collision-safe against the last map) until a fresh map arrives
};

/// Which time the header.stamp of a joint command carries.
enum class CommandStamp {
  kCycle,   ///< the cycle's time (CLOCK_REALTIME), the ROS convention
  kTarget,  ///< the stamp of the newest operator pose used (end-to-end latency measurement)
};

struct NodeConfig {
  std::string source = "defaults";  ///< the file this came from, for messages
  std::string scene = "ur10e_box";  ///< embedded scene name or scene YAML path (relative: to the config file)

  struct Node {
    std::string name = "cdik";  ///< ROS node name (ros_discovery_info, parameters)
    std::string ros_namespace = "/";
    /// The ROS 2 graph layout of ros_discovery_info (Humble: 24-byte Gid; Iron and later: 16); auto: follow
    /// the first ROS 2 peer seen (cdik/ros_dds/node_graph.hpp).
    ros_dds::RosDistro ros_distro = ros_dds::RosDistro::kAuto;
  } node;

  struct Dds {
    int domain_id = 0;     ///< 0..232
    std::string qos_file;  ///< empty: the project's qos/cdik_qos.xml
    std::string participant_profile = "cdik_participant";
  } dds;

  struct Topics {
    /// The operator's target pose of each chain; "{chain}" is replaced by the chain name.
    std::string target_pose = "/{chain}/target_pose";
    std::map<std::string, std::string> target_pose_by_chain;  ///< per-chain overrides
    std::string joint_states = "/joint_states";
    std::string joint_command = "/cdik/joint_command";
    std::string status = "/cdik/status";
    std::string octomap_binary = "/octomap_binary";
    std::string octomap_full = "/octomap_full";
    bool octomap_full_enabled = false;
  } topics;

  /// Profile names in the QoS file (Fast DDS 2.9: <publisher>/<subscriber> profiles).
  struct Qos {
    std::string pose_reader = "cdik_pose_reader";  ///< deadline-monitored: publishers offering the deadline
    /// A second pose reader per chain for publishers that offer no deadline (ROS 2's default QoS, `ros2 topic
    /// pub`); a writer both match is read through pose_reader only. Empty: none.
    std::string pose_reader_any = "cdik_pose_reader_no_deadline";
    std::string joint_states_reader = "cdik_joint_states_reader";
    std::string obstacle_reader = "cdik_obstacle_reader";
    std::string command_writer = "cdik_command_reliable_writer";  ///< RELIABLE: ROS 2 default subscribers match
    std::string controller_writer = "cdik_controller_writer";
    std::string status_writer = "cdik_status_writer";
    /// Every deadline is loop period + this allowance, in s (Fast DDS fires deadline callbacks up to 1 ms
    /// early and half the gaps of an exactly periodic stream are a little over the period).
    double deadline_allowance = 0.004;
  } qos;

  struct Loop {
    LoopTrigger trigger = LoopTrigger::kTimer;
    bool sched_fifo = false;  ///< run the loop thread SCHED_FIFO (needs CAP_SYS_NICE or rtprio limits)
    int sched_priority = 80;  ///< 1..99
    int cpu = -1;             ///< pin the loop thread to this CPU; -1: no pinning
    bool mlockall = false;    ///< lock all current and future pages (needs CAP_IPC_LOCK or memlock limits)
    /// 1..99: Fast DDS's own threads (the transports' receive threads that run the pose callbacks, events) are
    /// created SCHED_FIFO at this priority, so an arriving pose reaches a SCHED_FIFO loop without waiting for
    /// a CPU behind other processes; 0: they run SCHED_OTHER. Allowed only below sched_priority, with sched_fifo.
    int dds_priority = 0;
    /// s, [0, 0.002]: instead of sleeping to the next expected wake-up (timer: the schedule; pose: one period
    /// after the last pose), sleep to this long before it and busy-poll from there (pose: until this long
    /// after it, then sleep again). An idle CPU's wake-up makes the next cycle 2-3x slower on a VM (step()
    /// and write() run cache- and frequency-cold); this trades up to 2 x busy_wait of CPU per period for
    /// that. 0: always sleep. Do not pin Fast DDS's threads to the loop's CPU with it (they deliver the pose).
    double busy_wait = 0.0;
  } loop;

  struct State {
    StateSource source = StateSource::kInternal;
    double timeout = 0.1;  ///< s; joint_states older than this: fault (hold on the last command)
  } state;

  struct Startup {
    double joint_states_wait = 2.0;  ///< s to wait for a complete /joint_states (state.source joint_states)
    bool ik_first_pose = true;       ///< internal state without initial_q: start at a collision-free IK of
                                     ///< the first operator poses
    double first_pose_wait = 5.0;    ///< s to wait for those first poses (then: default posture)
    /// s, [0, 30]: after the first poses, the operator's poses of this long are collected, and the IK branch
    /// chosen is one that keeps the clearance of every link along them (core/ik_search.hpp); the robot starts
    /// on it at the latest pose. 0: the first pose alone.
    double first_poses_window = 0.5;
  } startup;

  struct Input {
    double max_pose_age = 0.1;           ///< s; a pose stamped longer ago (or as far ahead) is stale; 0: off
    double quaternion_tolerance = 1e-3;  ///< | |q| - 1 | above this: rejected
    /// s: while one publisher drives a chain, another's poses are refused until the first has sent none for this
    /// long (pose_ownership.hpp); 0: every publisher's poses are taken
    double operator_handover = 0.25;
  } input;

  struct Command {
    JointNamePrefix joint_name_prefix = JointNamePrefix::kAuto;
    CommandStamp stamp = CommandStamp::kCycle;
    /// Write the command from the cdik-cmd-write thread (command_relay.hpp) instead of the loop: required with a
    /// RELIABLE command writer (its write() allocates); false writes on the loop (BEST_EFFORT profiles only).
    bool writer_thread = true;
  } command;

  /// Optional std_msgs/Float64MultiArray for ros2_control forward position / velocity controllers.
  struct ControllerOutput {
    bool enabled = false;
    std::string topic = "/forward_position_controller/commands";
    ControllerInterface interface = ControllerInterface::kPosition;
  } controller_output;

  struct Status {
    double rate = 25.0;  ///< Hz
  } status;

  /// DDS Security from an SROS2 keystore (cdik/ros_dds/security.hpp); ROS 2's ROS_SECURITY_* variables apply
  /// over these when the node starts.
  struct Security {
    bool enabled = false;  ///< plaintext by default (development)
    std::string keystore;  ///< the keystore folder; relative: to the config file
    std::string enclave = "/cdik";
    bool enforce = true;  ///< strategy: enforce (a missing file stops the start) or permissive
  } security;

  /// The visual topics (visual_publisher.hpp): /robot_description, /tf_static, /tf, the markers.
  struct Visual {
    bool enabled = false;
    double rate = 30.0;         ///< Hz, /tf and the moving markers
    double map_period = 2.0;    ///< s: the obstacle and map markers again at least this often
    int max_map_boxes = 20000;  ///< OctoMap boxes drawn at most
    std::string robot_description_topic = "/robot_description";
    std::string markers_topic = "/cdik/markers";
    std::string tf_topic = "/tf";  ///< tf2's names; a namespaced tf (e.g. /arm1/tf) only if its consumers remap
    std::string tf_static_topic = "/tf_static";
    std::string robot_description_writer = "cdik_robot_description_writer";  ///< QoS profiles
    std::string tf_writer = "cdik_tf_writer";
    std::string tf_static_writer = "cdik_tf_static_writer";
    std::string markers_writer = "cdik_markers_writer";
  } visual;

  struct Obstacles {
    bool enabled = true;  ///< subscribe the OctoMap topics
    StaleMapPolicy on_stale = StaleMapPolicy::kKeep;
    /// Maps with a larger payload are refused (the reason on /cdik/status), bytes, [1 KiB, 1 GiB]: a map over the
    /// DDS reader's or the host's means is refused rather than decoded.
    int max_map_bytes = 64 << 20;
  } obstacles;

  struct Logging {
    std::string level = "info";  ///< trace, debug, info, warn, error, critical, off
    std::string timing_csv;      ///< per-cycle timing log (empty: off); relative: to the working folder
  } logging;

  /// Controller parameters (controllerParameterSpecs() names) applied over the scene file's values.
  std::map<std::string, double> parameters;
};

/// The defaults (what `cdik_node` runs without --config).
NodeConfig defaultNodeConfig();

/// Loads and validates a config file. Throws NodeConfigError.
NodeConfig loadNodeConfig(const std::string& path);

/// Parses config YAML text; `source` names it in messages, `base_dir` resolves relative paths.
NodeConfig parseNodeConfig(const std::string& yaml_text, const std::string& source, const std::string& base_dir);

/// The target-pose topic of `chain`: its override, else the pattern with "{chain}" replaced.
std::string targetPoseTopic(const NodeConfig& config, const std::string& chain);

/// Empty when `name` is an absolute ROS topic name ("/a/b_c", no empty tokens, no trailing '/'); else why not.
std::string checkRosTopicName(const std::string& name);

const char* toString(LoopTrigger trigger);
const char* toString(StateSource source);
const char* toString(ControllerInterface interface);
const char* toString(JointNamePrefix prefix);
const char* toString(StaleMapPolicy policy);
const char* toString(CommandStamp stamp);

}  // namespace cdik::node
