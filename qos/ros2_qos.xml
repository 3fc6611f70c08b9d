<?xml version="1.0" encoding="UTF-8"?>
<!--
  ROS 2's QoS profiles (rmw/qos_profiles.h) as Fast DDS 2.9 profiles, and the deeper variants cdik's parameter
  server uses. Compiled into the cdik_ros_dds library (loaded before any profile lookup), so every component
  and tool has them without a file; installed beside cdik_qos.xml for reference. Same rules as cdik_qos.xml
  (integer durations, history in <topic><historyQos>, <publisher>/<subscriber> profiles); XCDR1 is set in code.
  History depth does not take part in matching: a deeper cdik endpoint matches the ROS profile it mirrors.
  The graph, parameter-event and service writers send a heartbeat every 100 ms (Fast DDS's default is 3 s): a
  late-joining reader (`ros2 node list`, `ros2 param`) learns of the TRANSIENT_LOCAL graph sample, or of a reply it
  missed, from the next heartbeat; with 3 s a new ROS 2 tool often gave up first ("Node not found"). (Cyclone
  DDS's default heartbeat interval is 100 ms.)
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- rmw_qos_profile_default (rclpy `10`, rclcpp `QoS(10)`): RELIABLE, VOLATILE, KEEP_LAST 10. -->
    <publisher profile_name="ros2_default_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </publisher>
    <subscriber profile_name="ros2_default_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>

    <!-- rmw_qos_profile_sensor_data: BEST_EFFORT, VOLATILE, KEEP_LAST 5. -->
    <publisher profile_name="ros2_sensor_data_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </publisher>
    <subscriber profile_name="ros2_sensor_data_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos><reliability><kind>BEST_EFFORT</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>

    <!-- rmw_qos_profile_services_default: RELIABLE, VOLATILE, KEEP_LAST 10. -->
    <publisher profile_name="ros2_services_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </publisher>
    <subscriber profile_name="ros2_services_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>

    <!-- rmw_qos_profile_parameter_events: RELIABLE, VOLATILE, KEEP_LAST 1000. -->
    <publisher profile_name="ros2_parameter_events_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </publisher>
    <subscriber profile_name="ros2_parameter_events_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>

    <!-- ros_discovery_info (rmw_dds_common's graph topic): RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1. -->
    <publisher profile_name="ros2_discovery_info_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </publisher>
    <subscriber profile_name="ros2_discovery_info_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </subscriber>

    <!-- cdik's service endpoints: the services profile, deeper (several clients may be answered before the
         first reply is acknowledged). The reply writer offers MANUAL_BY_TOPIC liveliness (infinite lease, so
         nothing to assert on a timer): a stronger offer than any client's AUTOMATIC request, and the only way
         a DataWriter sends a heartbeat on demand (assert_liveliness), which the first reply to each Cyclone
         DDS client needs ahead of it (components/ros_dds/include/cdik/ros_dds/service_server.hpp). -->
    <publisher profile_name="cdik_services_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability>
        <liveliness><kind>MANUAL_BY_TOPIC</kind></liveliness></qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </publisher>
    <subscriber profile_name="cdik_services_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>

    <!-- The parameter topic (parameters component): updates with the default profile, deeper; results
         TRANSIENT_LOCAL so that a results reader requesting it also gets outcomes written before it matched
         (a VOLATILE reader, any vendor's default, matches too). -->
    <publisher profile_name="cdik_parameter_updates_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </publisher>
    <subscriber profile_name="cdik_parameter_updates_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>
    <publisher profile_name="cdik_parameter_update_results_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>TRANSIENT_LOCAL</kind></durability></qos>
    </publisher>
    <subscriber profile_name="cdik_parameter_update_results_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos><reliability><kind>RELIABLE</kind></reliability><durability><kind>VOLATILE</kind></durability></qos>
    </subscriber>
  </profiles>
</dds>
