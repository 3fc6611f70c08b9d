# The interop scenario with real rclpy nodes against cdik_node (issue 11, point 5; test_rclpy_scenario.py): one
# ctest per distro x RMW and one across two network namespaces, each in a network and mount namespace of its own
# (../run_ros2_pytest.sh). Skipped (exit 77) where ../shared, the venv or the Debian packages are missing.
# Registered from ../CMakeLists.txt with add_subdirectory(scenario).
if(NOT CDIK_BUILD_NODE)
  return()
endif()

set(cdik_ros2_scenario_env
  "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}"
  "CDIK_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "CDIK_ROS2_DIR=${PROJECT_BINARY_DIR}/ros2"
  "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>"
  # The trajectory and the box map, made by the tools the Cyclone scenario uses (tests/interop).
  "CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>"
  "CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>"
  # The independent distance of the commands (cdik_reference against the map's voxels).
  "CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>")

set(test_file "${CMAKE_CURRENT_SOURCE_DIR}/test_rclpy_scenario.py")
set(cases)
foreach(distro IN ITEMS humble jazzy)
  foreach(rmw IN ITEMS fastrtps cyclonedds)
    list(APPEND cases "${distro}-${rmw}|test_scenario[${distro}-${rmw}]")
  endforeach()
endforeach()
list(APPEND cases "across_namespaces|test_across_namespaces")
foreach(entry IN LISTS cases)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 name)
  list(GET fields 1 selector)
  # Label ros2_scenario: in deploy/test.sh's ROS 2 run, and alone with `ctest -L ros2_scenario`
  # (tests/ros2/scenario/README.md).
  add_test(NAME cdik_ros2.scenario.${name}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/../run_ros2_pytest.sh" "${CDIK_VENV}" "${test_file}::${selector}")
  set_tests_properties(cdik_ros2.scenario.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 120
    LABELS "integration;ros2;ros2_scenario"
    ENVIRONMENT "${cdik_ros2_scenario_env}"
    # Seven processes and a 13 s trajectory on two cores: never beside another ROS 2 case.
    RESOURCE_LOCK cdik_ros2)
endforeach()
