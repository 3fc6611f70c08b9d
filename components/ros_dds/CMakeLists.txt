# cdik_ros_dds: the ROS 2 plumbing on a plain Fast DDS participant, one account of each for every component:
# ROS names, GUIDs and vendors, participants from profiles (with the discovery monitor), entities (RAII, type
# hashes in USER_DATA), diagnostic listeners, QoS by XML profile name (with ROS 2's profiles compiled in), the
# node graph (ros_discovery_info in Humble's and Jazzy's layouts) and services for both ROS 2 RMWs.

# ROS 2 Humble's layouts of types whose DDS name later distros kept for another layout: the 24-byte graph types
# (registered under the ROS name by node_graph.cpp) and Marker (by the node's visual topics); they include the
# common types of idl/ (cdik_msgs). Linked privately by cdik's own libraries, never installed.
file(GLOB_RECURSE cdik_ros_dds_idl_files CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/idl"
  "${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl")
cdik_generate_idl(cdik_ros_dds_idl_sources cdik_ros_dds_gen_dir IDL_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/idl"
  IDLS ${cdik_ros_dds_idl_files} INCLUDE_DIRS "${PROJECT_SOURCE_DIR}/idl")
add_library(cdik_ros_dds_humble_types STATIC ${cdik_ros_dds_idl_sources})
set_target_properties(cdik_ros_dds_humble_types PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(cdik_ros_dds_humble_types PUBLIC "$<BUILD_INTERFACE:${cdik_ros_dds_gen_dir}>")
target_link_libraries(cdik_ros_dds_humble_types PUBLIC cdik_msgs fastcdr fastrtps)
target_compile_options(cdik_ros_dds_humble_types PRIVATE -w)

# The ROS 2 QoS profiles (qos/ros2_qos.xml) as a string in the library.
set(cdik_ros2_qos_xml "${PROJECT_SOURCE_DIR}/qos/ros2_qos.xml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${cdik_ros2_qos_xml}")
file(READ "${cdik_ros2_qos_xml}" CDIK_ROS2_QOS_XML)
configure_file(src/ros2_qos_xml.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/ros2_qos_xml.hpp" @ONLY)

include(type_hash/type_hashes.cmake)
cdik_generate_type_hashes(cdik_ros_dds_type_hashes_cpp "${PROJECT_SOURCE_DIR}/idl")

add_library(cdik_ros_dds SHARED
  src/diagnostics.cpp
  src/discovery.cpp
  src/fastdds_log.cpp
  src/entities.cpp
  src/guid.cpp
  src/names.cpp
  src/node_graph.cpp
  src/participant.cpp
  src/qos.cpp
  src/security.cpp
  src/raw_payload.cpp
  src/sedp_heartbeat_repeater.cpp
  src/unicast_udp_transport.cpp
  ${cdik_ros_dds_type_hashes_cpp})
add_library(cdik::ros_dds ALIAS cdik_ros_dds)
set_target_properties(cdik_ros_dds PROPERTIES EXPORT_NAME ros_dds OUTPUT_NAME cdik_ros_dds)
cdik_strict_warnings(cdik_ros_dds)
target_include_directories(cdik_ros_dds
  PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
target_link_libraries(cdik_ros_dds PUBLIC cdik_msgs fastrtps fastcdr spdlog::spdlog Threads::Threads
  PRIVATE cdik_ros_dds_humble_types OpenSSL::Crypto)

install(TARGETS cdik_ros_dds LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
