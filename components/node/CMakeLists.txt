# cdik node: the Fast DDS participant around the motion core (topics, QoS profiles, the 125 Hz loop, safety
# behaviours), plus the scripted operator, the command listener and the latency benchmark.

add_library(cdik_node_lib STATIC
  src/command_relay.cpp
  src/command_writer.cpp
  src/config_mailbox.cpp
  src/control_loop.cpp
  src/dds_support.cpp
  src/input_intake.cpp
  src/input_rejections.cpp
  src/joint_naming.cpp
  src/joint_state_validation.cpp
  src/logging.cpp
  src/loop_wakeup.cpp
  src/node.cpp
  src/node_config.cpp
  src/obstacle_seam.cpp
  src/pose_ownership.cpp
  src/pose_validation.cpp
  src/realtime_setup.cpp
  src/startup_settle.cpp
  src/startup_state.cpp
  src/status_publisher.cpp)
cdik_strict_warnings(cdik_node_lib)
target_include_directories(cdik_node_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(cdik_node_lib
  PUBLIC cdik_core cdik_msgs cdik_ros_dds fastrtps fastcdr spdlog::spdlog Threads::Threads
  PRIVATE yaml-cpp)
# Where the QoS profiles are found when the config does not name a file (see dds_support.hpp).
# First relative to the executable (an install under any prefix), then the source tree, then the configured prefix.
file(RELATIVE_PATH cdik_bin_to_qos_file "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_DATADIR}/cdik/qos/cdik_qos.xml")
target_compile_definitions(cdik_node_lib PRIVATE CDIK_BIN_TO_QOS_FILE="${cdik_bin_to_qos_file}"
  CDIK_SOURCE_QOS_FILE="${PROJECT_SOURCE_DIR}/qos/cdik_qos.xml"
  CDIK_INSTALL_QOS_FILE="${CMAKE_INSTALL_FULL_DATADIR}/cdik/qos/cdik_qos.xml")

# OctoMap ingestion behind the obstacle seam (the node library itself does not depend on components/obstacles).
add_library(cdik_node_obstacles STATIC src/octomap_pipeline.cpp)
cdik_strict_warnings(cdik_node_obstacles)
target_link_libraries(cdik_node_obstacles PUBLIC cdik_node_lib cdik_obstacles PRIVATE spdlog::spdlog)

# Runtime parameters on the node's participant (components/parameters); the node library stays independent.
add_library(cdik_node_parameters STATIC src/node_parameters.cpp)
cdik_strict_warnings(cdik_node_parameters)
target_link_libraries(cdik_node_parameters PUBLIC cdik_node_lib cdik_controller_parameters PRIVATE spdlog::spdlog)

# The visual topics behind the visual seam (visual_output.hpp): frames and URDF from components/visual, markers
# of the maps in use from the OctoMap pipeline, Marker in Humble's layout too.
add_library(cdik_node_visual STATIC src/visual_publisher.cpp src/visual_markers.cpp)
cdik_strict_warnings(cdik_node_visual)
target_link_libraries(cdik_node_visual PUBLIC cdik_node_lib cdik_node_obstacles cdik_visual cdik_ros_dds_humble_types
  PRIVATE spdlog::spdlog)

# systemd's notify protocol (READY, WATCHDOG, STOPPING) for the service unit deploy/systemd/cdik.service: only the
# node links libsystemd.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(cdik_node_service_notify STATIC src/service_notify.cpp)
cdik_strict_warnings(cdik_node_service_notify)
target_include_directories(cdik_node_service_notify PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(cdik_node_service_notify PRIVATE PkgConfig::SYSTEMD spdlog::spdlog)

add_executable(cdik_node apps/cdik_node.cpp)
cdik_strict_warnings(cdik_node)
target_link_libraries(cdik_node PRIVATE cdik_node_lib cdik_node_obstacles cdik_node_parameters cdik_node_visual
  cdik_node_service_notify CLI11::CLI11)

# The operator, the listener and the benchmark share the argument and DDS plumbing of apps/app_support.
add_library(cdik_node_app_support STATIC apps/app_support.cpp)
cdik_strict_warnings(cdik_node_app_support)
target_link_libraries(cdik_node_app_support PUBLIC cdik_node_lib CLI11::CLI11)

add_executable(cdik-operator apps/cdik_operator.cpp)
cdik_strict_warnings(cdik-operator)
target_link_libraries(cdik-operator PRIVATE cdik_node_app_support cdik_tools CLI11::CLI11)

add_executable(cdik-listener apps/cdik_listener.cpp)
cdik_strict_warnings(cdik-listener)
target_link_libraries(cdik-listener PRIVATE cdik_node_app_support cdik_reference CLI11::CLI11)

add_executable(cdik-latency-bench apps/cdik_latency_bench.cpp)
cdik_strict_warnings(cdik-latency-bench)
target_link_libraries(cdik-latency-bench PRIVATE cdik_node_app_support cdik_tools CLI11::CLI11)
# The benchmark starts the cdik_node beside it (build or install folder), else this one.
target_compile_definitions(cdik-latency-bench PRIVATE CDIK_NODE_EXE="$<TARGET_FILE:cdik_node>")
add_dependencies(cdik-latency-bench cdik_node)

install(TARGETS cdik_node cdik-operator cdik-listener cdik-latency-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The QoS profiles the node and the tools load (CDIK_INSTALL_QOS_FILE above points here).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/qos/" DESTINATION ${CMAKE_INSTALL_DATADIR}/cdik/qos)  # ros2_qos.xml for reference

if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
