<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>cdik_msgs</name>
  <version>0.1.0</version>
  <description>
    cdik's own messages (Status, ChainStatus, ParameterUpdateResult) as a ROS 2 interface package, so that ROS 2
    tools can show and echo what cdik_node publishes (e.g. ros2 topic echo /cdik/status). The DDS contracts in
    cdik's idl/cdik_msgs/msg/*.idl are the source of truth; these .msg files mirror them field for field.
  </description>
  <maintainer email="maintainers@users.noreply.cdik.example">cdik maintainers</maintainer>
  <license>TODO</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <!-- Status carries a std_msgs/Header; ParameterUpdateResult two rcl_interfaces/ParameterValue. -->
  <depend>std_msgs</depend>
  <depend>rcl_interfaces</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
