# cdik node configuration: `cdik_node --config deploy/cdik.yaml`. Every field is optional (the values below
# are the defaults, which is also what `cdik_node` runs without --config) and every field is validated at
# start-up: a mistake stops the node with exit code 2 and a message naming the field, the value and what is
# allowed. Relative paths are relative to this file. Check a file without running: cdik_node --config F --check-config

# The scene: an embedded scene name (ur10e_box: the paper's UR10e and box; bimanual_ur5: two UR5 with chains
# "left" and "right") or the path of a scene YAML (README "Scene files").
scene: ur10e_box

node:
  name: cdik          # ROS node name: [A-Za-z_][A-Za-z0-9_]* (the DDS participant name; ros_discovery_info)
  namespace: /        # ROS namespace: "/" or an absolute name
  ros_distro: auto    # the ROS 2 graph layout: humble (24-byte Gid), jazzy (Iron and later, 16 bytes), or auto:
                      # follow the first ROS 2 peer seen (its ros_discovery_info writer's type hash or none)

dds:
  domain_id: 0                       # 0..232 (ROS_DOMAIN_ID of the ROS 2 nodes to talk to)
  # qos_file: ../qos/cdik_qos.xml    # Fast DDS XML profiles; default: $CDIK_QOS_FILE, then the project's
                                     # qos/cdik_qos.xml (an install's share/cdik/qos beside bin/, then the source tree)
  participant_profile: cdik_participant   # transports: cdik_participant (UDPv4, 4 MiB buffers: safe beside any
                                          # peer), cdik_participant_shm_udp / cdik_participant_shm (shared memory:
                                          # only where every Fast DDS process on the host is 2.9.x; qos/README.md)

topics:                              # ROS topic names (absolute); on the wire as rt/<name> with ROS 2 types
  target_pose: /{chain}/target_pose  # geometry_msgs/PoseStamped per chain; {chain} is the chain name
  # chains:                          # per-chain overrides of the pattern (names must be scene chains)
  #   arm: {target_pose: /teleop/arm_pose}
  joint_states: /joint_states        # sensor_msgs/JointState, read with state.source: joint_states
  joint_command: /cdik/joint_command # sensor_msgs/JointState written every cycle (names, positions, velocities)
  status: /cdik/status               # cdik_msgs/Status written at status.rate
  octomap_binary: /octomap_binary    # octomap_msgs/Octomap (binary trees)
  octomap_full: /octomap_full        # octomap_msgs/Octomap (full trees)
  octomap_full_enabled: false        # true: subscribe octomap_full as well

qos:                                 # profile names in the QoS file (Fast DDS 2.9 <publisher>/<subscriber>)
  pose_reader: cdik_pose_reader      # BEST_EFFORT KEEP_LAST 1 DEADLINE (publishers offering it: DDS monitors it)
  pose_reader_any: cdik_pose_reader_no_deadline  # a second reader for publishers offering no deadline (ROS 2's
                                     # default QoS, `ros2 topic pub`); "" turns it off
  joint_states_reader: cdik_joint_states_reader
  obstacle_reader: cdik_obstacle_reader   # RELIABLE TRANSIENT_LOCAL KEEP_LAST 1; cdik_obstacle_reader_volatile
  command_writer: cdik_command_reliable_writer  # RELIABLE KEEP_LAST 1 DEADLINE (ROS 2 default subscribers match);
                                          # cdik_command_writer: BEST_EFFORT, needs command.writer_thread: false
  controller_writer: cdik_controller_writer
  status_writer: cdik_status_writer       # RELIABLE TRANSIENT_LOCAL KEEP_LAST 1
  deadline_allowance: 0.004          # s, (0, 0.1]: every deadline = loop period (1 / loop_rate) + this

loop:
  trigger: timer       # timer: a cycle every period (absolute-time clock_nanosleep);
                       # pose: a cycle on each arriving pose, the timer as watchdog (period + allowance)
  sched_fifo: false    # run the loop thread SCHED_FIFO (fails loudly without CAP_SYS_NICE / rtprio)
  sched_priority: 80   # 1..99
  cpu: -1              # pin the loop thread to this CPU, -1..1023 (-1: no pinning)
  mlockall: false      # lock all pages (fails loudly without CAP_IPC_LOCK / memlock limit)
  dds_priority: 0      # 1..99: Fast DDS's threads (pose callbacks) SCHED_FIFO at this priority; 0: SCHED_OTHER
  busy_wait: 0.0      # s, [0, 0.002]: busy-poll this long before each expected wake-up (timer: the schedule;
                       # pose: one period after the last pose, until this long after) instead of sleeping:
                       # lower latency (README "Latency"), up to 2 x this of CPU per period; 0: sleep

state:
  source: internal     # internal: integrate the commands (simulation, position-controlled robots);
                       # joint_states: the measured state from topics.joint_states
  timeout: 0.1         # s, (0, 10]: joint states older than this (or incomplete) -> FAULT and hold

startup:
  joint_states_wait: 2.0   # s, [0, 600]: wait this long for a complete /joint_states (source joint_states)
  ik_first_pose: true      # internal state, no initial_q in the scene: start at a collision-free IK of the
                           # first operator poses (else the chains' default postures)
  first_pose_wait: 5.0     # s, [0, 600]: wait this long for those first poses
  first_poses_window: 0.5  # s, [0, 30]: then collect the operator's poses this long; the IK branch chosen
                           # keeps every link's clearance along them (0: the first pose alone)

input:
  max_pose_age: 0.1          # s, [0, 3600]: reject a pose stamped longer ago (or as far ahead); 0: no check
  quaternion_tolerance: 0.001  # (0, 0.1]: reject a pose whose | |q| - 1 | is larger
  operator_handover: 0.25    # s, [0, 60]: one publisher drives a chain; another's poses are refused ("second
                             # publisher") until the first has sent none this long; 0: take every publisher's

command:
  joint_name_prefix: auto  # auto: URDF names for one chain, "<chain>_<joint>" for several; none; chain
  stamp: cycle             # cycle: the cycle's time; target: the stamp of the newest operator pose used
  writer_thread: true      # write the command from the cdik-cmd-write thread (a RELIABLE write allocates: never on
                           # the loop); false: write on the loop (BEST_EFFORT command writers only)

controller_output:         # std_msgs/Float64MultiArray for a ros2_control forward command controller
  enabled: false
  topic: /forward_position_controller/commands
  interface: position      # position | velocity (data in /cdik/joint_command's joint order)

status:
  rate: 25.0               # Hz, (0, 1000]

visual:                    # the visual topics for RViz, Foxglove and a browser view (components/node visual_publisher.hpp)
  enabled: true            # /robot_description, /tf_static, /tf, /cdik/markers (default off without this file)
  rate: 30.0               # Hz, (0, 125]: /tf and the moving markers, from a thread of their own
  map_period: 2.0          # s: the obstacle and OctoMap markers again at least this often (and on a new map)
  max_map_boxes: 20000     # OctoMap boxes drawn at most, the nearest to the scene origin first
  topics: {robot_description: /robot_description, markers: /cdik/markers, tf: /tf, tf_static: /tf_static}
  qos:                     # RELIABLE; TRANSIENT_LOCAL KEEP_LAST 1 for the URDF and the static frames
    robot_description_writer: cdik_robot_description_writer
    tf_static_writer: cdik_tf_static_writer
    tf_writer: cdik_tf_writer          # VOLATILE KEEP_LAST 100 (tf2's dynamic broadcaster)
    markers_writer: cdik_markers_writer  # VOLATILE KEEP_LAST 10

obstacles:
  enabled: true            # subscribe the OctoMap topics
  on_stale: keep           # keep: keep avoiding the last map; hold: hold until a fresh map
                           # (stale: older than the controller parameter obstacle_timeout)
  max_map_bytes: 67108864  # [1024, 1073741824]: a map with a larger payload is refused with the reason

logging:
  level: info              # trace, debug, info, warn, error, critical, off
  timing_csv: ""           # per-cycle timing log (wake-up lateness, step, write, CPU); empty: off

# Controller parameters over the scene file's values (names, units, ranges: the README table "Parameters",
# generated from the one declaration in components/core/src/controller_config.cpp, which the runtime
# parameter services use too; `cdik-param dump` prints a section that loads here). For example:
parameters:
  clearance: 0.010         # m
  hold_timeout: 0.012      # s: no operator pose for one deadline (period + allowance) -> hold
