cmake_minimum_required(VERSION 3.25)
project(cdik VERSION 0.1.0 LANGUAGES CXX)

# cdik: collision-safe CLIK over Fast DDS. Components, in dependency order:
#   msgs (generated ROS 2 type support) -> core (algorithm, no DDS) -> obstacles (OctoMap ingestion)
#   -> ros_dds (ROS 2 plumbing on Fast DDS) -> parameters -> node (the DDS participant) -> tools (tracker, benchmarks).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CDIK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CDIK_BUILD_TESTS "Build the tests" ON)
option(CDIK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(CDIK_BUILD_NODE "Build the DDS node and tools (off: msgs + core only)" ON)
# libFuzzer targets (need clang with libFuzzer: Debian's clang + libclang-rt-14-dev): the OctoMap decoder's
# (components/obstacles/fuzz) and those of tests/fuzz (config, scene, pose, joint-state and parameter inputs).
option(CDIK_FUZZ "Build the fuzz targets (a clang sub-build; needs clang)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CdikWarnings)
include(CdikIdl)
include(CdikTesting)
# The Debian package (cpack -G DEB) and its install RPATH: before any target exists.
include(packaging)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(octomap REQUIRED)
find_package(urdfdom REQUIRED)  # no version file is installed by Debian
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Qhull REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS Security: the enclave's certificates checked at start-up (components/ros_dds)
find_package(tinyxml2 REQUIRED)  # the scene URDF of /robot_description (components/visual)
find_package(Threads REQUIRED)

if(CDIK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CDIK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where ../shared lives (tests that use it skip cleanly when it is absent).
set(CDIK_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "The shared test data folder")
set(CDIK_VENV "${CMAKE_CURRENT_SOURCE_DIR}/.venv" CACHE PATH "Python venv with the test peers")

add_subdirectory(components/msgs)
add_subdirectory(components/core)
add_subdirectory(components/reference)
add_subdirectory(components/obstacles)
add_subdirectory(components/visual)
if(CDIK_BUILD_NODE)
  add_subdirectory(components/ros_dds)
  add_subdirectory(components/parameters)
  add_subdirectory(components/node)
  add_subdirectory(components/tools)
  add_subdirectory(components/recorder)
  add_subdirectory(components/viewer)
endif()
if(CDIK_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The exported package: find_package(cdik) gives cdik::msgs, cdik::core, cdik::obstacles.
install(EXPORT cdikTargets NAMESPACE cdik:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdik)
configure_package_config_file(cmake/cdikConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/cdikConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdik)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/cdikConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cdikConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/cdikConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdik)
install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cdik/idl)
