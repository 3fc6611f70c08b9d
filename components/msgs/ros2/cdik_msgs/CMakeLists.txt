# cdik_msgs as a ROS 2 interface package: the .msg mirrors of cdik's DDS contracts (idl/cdik_msgs/msg/*.idl).
# Build it in a colcon workspace (colcon build --packages-select cdik_msgs) or with plain CMake against a sourced
# ROS 2 install; components/msgs/ros2/test_ros2_package.py checks the .msg files against the IDL and builds it.
cmake_minimum_required(VERSION 3.8)
project(cdik_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(rcl_interfaces REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/ChainStatus.msg"
  "msg/ParameterUpdateResult.msg"
  "msg/Status.msg"
  DEPENDENCIES std_msgs rcl_interfaces)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
