# The libFuzzer targets of what cdik decodes from outside, built with clang by tests/fuzz/CMakeLists.txt as a
# sub-build of the main build. What the targets test, and what it needs, is compiled here, instrumented: cdik_core
# (the scene reader, and the scene the pose checks are built on), the node's config reader and input checks, the
# parameter table and its wire conversion, the generated types they decode (from the main build's fastddsgen
# output). The main build's libcdik_ros_dds.so gives the config reader parseRosDistro() and the topic-name check,
# uninstrumented (they live beside the DDS plumbing).
cmake_minimum_required(VERSION 3.25)
project(cdik_fuzz_targets LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
foreach(required CDIK_SOURCE_DIR CDIK_MSGS_GEN_DIR CDIK_SHARE_DIR CDIK_ROS_DDS_LIBRARY)
  if(NOT ${required})
    message(FATAL_ERROR "${required} is not set (tests/fuzz/CMakeLists.txt passes it)")
  endif()
endforeach()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(Qhull REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

set(components "${CDIK_SOURCE_DIR}/components")
# Libraries get the coverage and sanitizer instrumentation; the fuzz executables also libFuzzer's main.
set(cdik_fuzz_instrument -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)
set(cdik_fuzz_warnings -Wall -Wextra -Werror)

file(GLOB cdik_core_sources CONFIGURE_DEPENDS "${components}/core/src/*.cpp" "${components}/core/src/distance/*.cpp")
add_library(cdik_fuzz_core STATIC ${cdik_core_sources})
target_include_directories(cdik_fuzz_core PUBLIC "${components}/core/include")
# package://cdik_description: the main build's generated descriptions.
target_compile_definitions(cdik_fuzz_core PRIVATE CDIK_BUILD_SHARE_DIR="${CDIK_SHARE_DIR}")
target_compile_options(cdik_fuzz_core PRIVATE ${cdik_fuzz_instrument} ${cdik_fuzz_warnings})
target_link_libraries(cdik_fuzz_core
  PUBLIC Eigen3::Eigen fcl
  PRIVATE assimp::assimp urdfdom::urdfdom_model yaml-cpp Qhull::qhull_r spdlog::spdlog)

# The generated types the targets decode (and what they include). Compiled without warnings: they are fastddsgen's.
file(GLOB cdik_msgs_sources CONFIGURE_DEPENDS
  "${CDIK_MSGS_GEN_DIR}/builtin_interfaces/msg/*.cxx" "${CDIK_MSGS_GEN_DIR}/std_msgs/msg/Header*.cxx"
  "${CDIK_MSGS_GEN_DIR}/geometry_msgs/msg/*.cxx" "${CDIK_MSGS_GEN_DIR}/sensor_msgs/msg/JointState*.cxx"
  "${CDIK_MSGS_GEN_DIR}/rcl_interfaces/msg/*.cxx" "${CDIK_MSGS_GEN_DIR}/rcl_interfaces/srv/*.cxx")
add_library(cdik_fuzz_msgs STATIC ${cdik_msgs_sources})
target_include_directories(cdik_fuzz_msgs SYSTEM PUBLIC "${CDIK_MSGS_GEN_DIR}")
target_compile_options(cdik_fuzz_msgs PRIVATE ${cdik_fuzz_instrument} -w)
target_link_libraries(cdik_fuzz_msgs PUBLIC fastcdr fastrtps)

# cdik_fuzz_target(<name> SOURCES <files...> LIBS <libraries...>): the executable cdik_fuzz_<name>.
function(cdik_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(cdik_fuzz_${name} ${ARG_SOURCES})
  target_compile_options(cdik_fuzz_${name} PRIVATE
    -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer ${cdik_fuzz_warnings})
  target_link_options(cdik_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(cdik_fuzz_${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/.." "${components}/node/include"
    "${components}/ros_dds/include" "${components}/parameters/include" "${components}/parameters/src")
  target_compile_definitions(cdik_fuzz_${name} PRIVATE CDIK_SOURCE_DIR="${CDIK_SOURCE_DIR}")
  target_link_libraries(cdik_fuzz_${name} PRIVATE ${ARG_LIBS})
endfunction()

cdik_fuzz_target(node_config SOURCES fuzz_node_config.cpp "${components}/node/src/node_config.cpp"
  LIBS cdik_fuzz_core "${CDIK_ROS_DDS_LIBRARY}" yaml-cpp fastrtps)
cdik_fuzz_target(scene_file SOURCES fuzz_scene_file.cpp LIBS cdik_fuzz_core)
cdik_fuzz_target(scene_urdf SOURCES fuzz_scene_urdf.cpp LIBS cdik_fuzz_core console_bridge)
cdik_fuzz_target(pose_validation SOURCES fuzz_pose_validation.cpp "${components}/node/src/pose_validation.cpp"
  LIBS cdik_fuzz_core cdik_fuzz_msgs)
cdik_fuzz_target(joint_state_validation
  SOURCES fuzz_joint_state_validation.cpp "${components}/node/src/joint_state_validation.cpp"
  LIBS cdik_fuzz_msgs Eigen3::Eigen)
target_include_directories(cdik_fuzz_joint_state_validation PRIVATE "${components}/core/include")
set(cdik_parameters_sources parameter_store parameter_value parameter_declaration numeric_view wire_conversion
  parameter_queries controller_parameters)
list(TRANSFORM cdik_parameters_sources PREPEND "${components}/parameters/src/")
list(TRANSFORM cdik_parameters_sources APPEND ".cpp")
cdik_fuzz_target(parameter_request SOURCES fuzz_parameter_request.cpp ${cdik_parameters_sources}
  LIBS cdik_fuzz_core cdik_fuzz_msgs fastrtps)
