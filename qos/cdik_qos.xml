<?xml version="1.0" encoding="UTF-8"?>
<!--
  cdik's Fast DDS 2.9 QoS profiles. qos/README.md documents each profile, the deadline jitter allowance and
  the ROS 2 QoS a ROS node must use to match. Validated by components/node/tests (xmllint against the 2.9.1
  fastRTPS_profiles.xsd, and loaded by Fast DDS itself).

  Rules this file follows (measured on Fast DDS 2.9, /work/shared/NOTES-toolchain.md):
  - durations are integer <sec> + <nanosec> (a fractional <sec> is silently read as 0; nanosec < 1e9);
  - history is in <topic><historyQos> (a <history> inside <qos> makes the whole file fail to load);
  - writer / reader profiles are <publisher> / <subscriber> (what 2.9's schema knows);
  - a participant's transports are named in its property "cdik.transports" (transport_ids of the
    descriptors below, comma-separated); cdik builds them with use_builtin_transports = false. Why not
    <userTransports>: Fast DDS 2.9.1's parser reads <userTransports><transport_id>, its own 2.9.1 XSD only
    allows <userTransports><id>, so no file using it both loads and validates;
  - every periodic deadline is loop period + allowance = 8 ms + 4 ms = 12 ms. The node replaces these
    values at run time by the ones derived from its loop_rate and qos.deadline_allowance, so that they
    can never disagree with the loop; the 12 ms written here is what that derivation gives by default.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Same-host peers: shared memory with a 4 MiB segment (the 512 KiB default makes a 1 MiB map fall
           back to a slow path: 11.5 ms round trip instead of 0.9 ms). -->
      <transport_descriptor>
        <transport_id>cdik_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
      <!-- Other hosts and non-Fast-DDS peers (rmw_cyclonedds): UDPv4 with 4 MiB socket buffers (the OS
           default 212,992 B made a 1 MiB map take 32.7 ms; 4 MiB gives 1.1-1.4 ms). -->
      <transport_descriptor>
        <transport_id>cdik_udpv4</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <!-- The default: UDPv4 alone. Shared memory is not in the default because Fast DDS 2.9.1's SHM transport
         aborts the process (boost::interprocess assertion in segment_manager.hpp) when a Fast DDS 2.14 participant
         (ROS 2 Jazzy's rmw_fastrtps_cpp) shares /dev/shm on the same domain, whichever starts first: the robot's
         safety node must never die because of a peer. -->
    <participant profile_name="cdik_participant">
      <rtps>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_udpv4</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Shared memory + UDPv4 (cdik's default before Jazzy peers were met): same-host Fast DDS peers over shared
         memory, everything else over UDP. Only where every Fast DDS process on the host is 2.9.x (cdik's tools,
         ROS 2 Humble's rmw_fastrtps_cpp on Debian's Fast DDS), see above. -->
    <participant profile_name="cdik_participant_shm_udp">
      <rtps>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_shm,cdik_udpv4</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Same host only, Fast DDS 2.9.x peers only: shared memory alone (each sample sent once). -->
    <participant profile_name="cdik_participant_shm">
      <rtps>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_shm</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- UDPv4 alone: the same as the default, under the name earlier configurations used. -->
    <participant profile_name="cdik_participant_udp">
      <rtps>
        <sendSocketBufferSize>4194304</sendSocketBufferSize>
        <listenSocketBufferSize>4194304</listenSocketBufferSize>
        <propertiesPolicy>
          <properties>
            <property>
              <name>cdik.transports</name>
              <value>cdik_udpv4</value>
            </property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>

    <!-- Operator poses, /<chain>/target_pose: the newest pose is all that matters. -->
    <publisher profile_name="cdik_pose_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </publisher>
    <subscriber profile_name="cdik_pose_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </subscriber>
    <!-- The node's pose reader for publishers that offer no deadline (a ROS 2 default publisher): a reader
         asking for a deadline does not match a writer offering none. The node's own hold watchdog still
         applies. -->
    <subscriber profile_name="cdik_pose_reader_no_deadline">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </subscriber>
    <!-- RELIABLE variants (lossy links where a repaired sample is still useful within the deadline). -->
    <publisher profile_name="cdik_pose_reliable_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </publisher>
    <subscriber profile_name="cdik_pose_reliable_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </subscriber>

    <!-- Joint commands, /cdik/joint_command (sensor_msgs/JointState), one per cycle. -->
    <publisher profile_name="cdik_command_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </publisher>
    <subscriber profile_name="cdik_command_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </subscriber>
    <publisher profile_name="cdik_command_reliable_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </publisher>
    <subscriber profile_name="cdik_command_reliable_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </subscriber>

    <!-- ros2_control forward command controllers, /<controller>/commands (std_msgs/Float64MultiArray): they
         subscribe RELIABLE (rclcpp SystemDefaultsQoS); a RELIABLE KEEP_LAST 1 writer never blocks. -->
    <publisher profile_name="cdik_controller_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
        <deadline>
          <period>
            <sec>0</sec>
            <nanosec>12000000</nanosec>
          </period>
        </deadline>
      </qos>
    </publisher>

    <!-- The measured robot state, /joint_states: BEST_EFFORT matches RELIABLE and BEST_EFFORT publishers
         (joint_state_broadcaster publishes with the ROS default, RELIABLE). No deadline: the node checks the
         state's age itself (state.timeout). -->
    <subscriber profile_name="cdik_joint_states_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </subscriber>
    <publisher profile_name="cdik_joint_states_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>BEST_EFFORT</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
    </publisher>

    <!-- Obstacle maps, /octomap_binary and /octomap_full (octomap_msgs/Octomap, up to MiBs): the newest map,
         delivered reliably, and to late joiners (octomap_server latches its maps). -->
    <subscriber profile_name="cdik_obstacle_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </subscriber>
    <!-- For map publishers that are VOLATILE (a ROS 2 default publisher): a TRANSIENT_LOCAL reader does not
         match a VOLATILE writer. -->
    <subscriber profile_name="cdik_obstacle_reader_volatile">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </subscriber>
    <!-- For map publishers (tests, tools). Write a map, then wait_for_acknowledgments before the next one:
         with KEEP_LAST 1 a newer write replaces a map still in transfer. -->
    <publisher profile_name="cdik_obstacle_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>

    <!-- The node's status, /cdik/status (cdik_msgs/Status, status.rate): reliable, and the latest one is
         kept for late joiners (a monitor started later sees the current state at once). -->
    <publisher profile_name="cdik_status_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </publisher>
    <subscriber profile_name="cdik_status_reader">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
    </subscriber>

    <!-- The visual topics (node config visual:), as ROS 2's own publishers of them offer: robot_state_publisher's
         /robot_description and tf2's static broadcaster keep the last sample for late joiners; tf2's dynamic
         broadcaster and RViz-style marker publishers are reliable and volatile. -->
    <publisher profile_name="cdik_robot_description_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>
    <publisher profile_name="cdik_tf_static_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>1</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>TRANSIENT_LOCAL</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>
    <publisher profile_name="cdik_tf_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>100</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>
    <publisher profile_name="cdik_markers_writer">
      <topic>
        <historyQos>
          <kind>KEEP_LAST</kind>
          <depth>10</depth>
        </historyQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
        </reliability>
        <durability>
          <kind>VOLATILE</kind>
        </durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </publisher>

  </profiles>
</dds>
