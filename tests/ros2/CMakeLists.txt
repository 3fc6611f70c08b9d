# Tests against real ROS 2 (the Humble and Jazzy builds in ../shared/ros2-*/): the harness smoke test and the
# cdik_msgs ROS 2 package (components/msgs/ros2/). One ctest per pytest case, each in a network and mount namespace
# of its own (run_ros2_pytest.sh), so cases can neither see each other's participants nor share /dev/shm. A case
# the machine cannot run (no venv, no ../shared, missing Debian packages, cdik_node not built) exits 77: skipped.
# Registered from tests/CMakeLists.txt with add_subdirectory(ros2).

set(cdik_ros2_env
  "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}"
  "CDIK_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "CDIK_ROS2_DIR=${PROJECT_BINARY_DIR}/ros2")
if(CDIK_BUILD_NODE)
  list(APPEND cdik_ros2_env "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>")
endif()

set(harness "${CMAKE_CURRENT_SOURCE_DIR}/test_ros2_harness.py")
get_filename_component(package "${CMAKE_CURRENT_SOURCE_DIR}/../../components/msgs/ros2/test_ros2_package.py"
  ABSOLUTE)
set(echo "${package}::test_topic_echo_status_from_cdik_node")
# ctest name | pytest selector | extra pytest arguments (one "-k expression", no ";") | needs cdik_node.
# Cases that run ROS 2 participants get one ctest each (so one namespace each); the others are grouped.
set(cdik_ros2_cases
  "harness.unpack|${harness}::test_trees_unpack_once_and_source_cleanly||"
  "harness.timeout|${harness}::test_ros2_command_timeout_returns_124||"
  "harness.isolation|${harness}::test_isolated_namespace||")
foreach(distro IN ITEMS humble jazzy)
  foreach(pair IN ITEMS fastrtps-to-cyclonedds cyclonedds-to-fastrtps)
    list(APPEND cdik_ros2_cases
      "harness.talker_listener.${distro}-${pair}|${harness}::test_talker_listener_across_rmws[${distro}-${pair}]||")
  endforeach()
  foreach(rmw IN ITEMS fastrtps cyclonedds)
    list(APPEND cdik_ros2_cases
      "harness.cdik_topics.${distro}-${rmw}|${harness}::test_cdik_node_topics_listed[${distro}-${rmw}]||node"
      "msgs_package.topic_echo.${distro}-${rmw}|${echo}[${distro}-${rmw}]||node")
  endforeach()
endforeach()
list(APPEND cdik_ros2_cases
  "msgs_package.msg_equals_idl|${package}|-k msg_equals_idl or every_idl or drift|"
  "msgs_package.interface_show|${package}::test_interface_show||"
  "msgs_package.type_hash|${package}::test_jazzy_type_hash_equals_ros_type_hash_script||")
# The real cdik_node on its default configuration against the ros2 CLI and rclpy nodes (test_cdik_cli.py; issue 11
# points 0, 1 and 3): one ctest per distro x RMW, each starting one node. Their timeouts are set below.
set(cli "${CMAKE_CURRENT_SOURCE_DIR}/test_cdik_cli.py")
set(cdik_cli_timeouts)  # ctest name | TIMEOUT (s): about 3 x the measured run
foreach(distro IN ITEMS humble jazzy)
  foreach(rmw IN ITEMS fastrtps cyclonedds)
    list(APPEND cdik_ros2_cases
      "cli.${distro}-${rmw}|${cli}::test_ros2_cli_against_the_node[${distro}-${rmw}]||node"
      "ros_defaults.${distro}-${rmw}|${cli}::test_ros_defaults_drive_the_node[${distro}-${rmw}]||node")
    list(APPEND cdik_cli_timeouts "cli.${distro}-${rmw}|120")  # measured 17-36 s
    list(APPEND cdik_cli_timeouts "ros_defaults.${distro}-${rmw}|45")  # measured 8-13 s
    # 20 `ros2 service call`s from new processes, all answered (measured 12-30 s).
    list(APPEND cdik_ros2_cases
      "fresh_clients.${distro}-${rmw}|${cli}::test_every_fresh_client_gets_a_reply[${distro}-${rmw}]||node")
    list(APPEND cdik_cli_timeouts "fresh_clients.${distro}-${rmw}|240")  # 20 x 8 s at worst
    # 12 `ros2 param get` with ROS 2's default spin from new processes, all finding the node (measured 15-20 s).
    list(APPEND cdik_ros2_cases
      "default_spin.${distro}-${rmw}|${cli}::test_fresh_cli_finds_the_node_with_the_default_spin[${distro}-${rmw}]||node")
    list(APPEND cdik_cli_timeouts "default_spin.${distro}-${rmw}|120")
  endforeach()
endforeach()
# The crash demonstration skips (exit 77) unless CDIK_ROS2_CRASH_DEMO=1 is in ctest's environment.
list(APPEND cdik_ros2_cases
  "jazzy_fastrtps_beside_the_node|${cli}::test_jazzy_fastrtps_beside_the_node||node"
  "jazzy_fastrtps_crash_demo|${cli}::test_jazzy_fastrtps_crash_demo||node"
  "jazzy_cyclonedds_on_another_host|${cli}::test_jazzy_cyclonedds_on_another_host||node")
list(APPEND cdik_cli_timeouts "jazzy_fastrtps_beside_the_node|40" "jazzy_fastrtps_crash_demo|40"  # 8-11 s
  "jazzy_cyclonedds_on_another_host|60")
# The secured node against rclpy nodes and the ros2 CLI in the keystore's enclaves (test_secured_rclpy.py, issue 14).
set(secured "${CMAKE_CURRENT_SOURCE_DIR}/test_secured_rclpy.py")
# Humble on rmw_fastrtps_cpp only: the docstring says why not Cyclone (an upstream handshake bug) or Jazzy's Fast DDS.
foreach(case IN ITEMS humble-fastrtps)
  list(APPEND cdik_ros2_cases
    "secured.${case}|${secured}::test_secured_ros2_nodes_drive_read_and_configure_the_node[${case}]||node")
  list(APPEND cdik_cli_timeouts "secured.${case}|180")
endforeach()
foreach(entry IN LISTS cdik_ros2_cases)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 name)
  list(GET fields 1 selector)
  list(GET fields 2 extra)
  list(GET fields 3 needs_node)
  if(needs_node AND NOT CDIK_BUILD_NODE)
    continue()
  endif()
  set(extra_args)
  if(extra)
    string(REGEX MATCH "^(-[a-z]) (.*)$" _ "${extra}")
    set(extra_args "${CMAKE_MATCH_1}" "${CMAKE_MATCH_2}")
  endif()
  add_test(NAME cdik_ros2.${name}
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_ros2_pytest.sh" "${CDIK_VENV}" "${selector}" ${extra_args})
  set_tests_properties(cdik_ros2.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    LABELS "integration;ros2"
    ENVIRONMENT "${cdik_ros2_env}"
    # The package builds share one build folder per distro (a file lock serialises them anyway); the rest is
    # light, but two ROS 2 cases at once on two cores slow each other's discovery.
    RESOURCE_LOCK cdik_ros2)
endforeach()
add_subdirectory(scenario)
# test_cdik_cli.py's cases: their own timeouts, and the circumnavigation tool (the operator's first pose).
if(CDIK_BUILD_NODE)
  foreach(entry IN LISTS cdik_cli_timeouts)
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 name)
    list(GET fields 1 timeout)
    set_tests_properties(cdik_ros2.${name} PROPERTIES TIMEOUT ${timeout})
    set_property(TEST cdik_ros2.${name} APPEND PROPERTY ENVIRONMENT
      "CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>")
  endforeach()
endif()
