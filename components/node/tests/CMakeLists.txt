# cdik node tests. Unit tests (gtest): config validation, pose checks, the lock-free handoffs, the loop's
# safety behaviour and allocation-freedom on the real motion core, the QoS profiles as Fast DDS reads them.
# Process tests (pytest, venv): the real node, operator and listener executables over real Fast DDS.

cdik_add_gtest(cdik_node_tests
  SOURCES test_node_config.cpp test_pose_validation.cpp test_joint_state_validation.cpp test_realtime_primitives.cpp
          test_config_and_names.cpp test_qos_profiles.cpp test_control_loop.cpp test_dds_endpoints.cpp
          test_status_loop_alive.cpp
  LIBS cdik_node_lib cdik_tools
  LABELS node)

# Its own executable: it interposes malloc for the whole process.
cdik_add_gtest(cdik_node_allocation_tests SOURCES test_control_loop_allocation.cpp
  LIBS cdik_node_lib cdik_node_obstacles cdik_tools)
target_include_directories(cdik_node_allocation_tests PRIVATE "${PROJECT_SOURCE_DIR}/components/obstacles/tests")

# OctoMap ingestion behind the obstacle seam (OctomapPipeline) and the start-up settle, without DDS.
cdik_add_gtest(cdik_node_obstacle_tests SOURCES test_octomap_pipeline.cpp
  LIBS cdik_node_lib cdik_node_obstacles cdik_tools
  LABELS node)
target_include_directories(cdik_node_obstacle_tests PRIVATE "${PROJECT_SOURCE_DIR}/components/obstacles/tests")

# The QoS XML against Fast DDS 2.9.1's schema (skipped when ../shared is absent).
add_test(NAME cdik_node_qos_xsd
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_qos_xsd.sh" "${CDIK_SHARED_DIR}" "${PROJECT_SOURCE_DIR}/qos")
set_tests_properties(cdik_node_qos_xsd PROPERTIES SKIP_RETURN_CODE 77 LABELS "unit")

# cdik-latency-bench runs (1 s, loop.busy_wait on) and measures both streams; its figures are deploy/bench.sh's.
add_test(NAME cdik_node_latency_bench_smoke
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/latency_bench_smoke.sh" "$<TARGET_FILE:cdik-latency-bench>"
          "${CMAKE_CURRENT_BINARY_DIR}/latency_bench_smoke")
set_tests_properties(cdik_node_latency_bench_smoke PROPERTIES TIMEOUT 120 LABELS "integration;node")

# Test and benchmark helper: publishes real (or spoiled) OctoMaps.
add_executable(cdik_node_test_map_publisher map_publisher.cpp ../apps/app_support.cpp)
cdik_strict_warnings(cdik_node_test_map_publisher)
target_link_libraries(cdik_node_test_map_publisher PRIVATE cdik_node_lib octomap octomath CLI11::CLI11)

# One ctest per pytest case of FILE: NAME_PREFIX.<case>, run from the project's venv by tests/run_venv_pytest.sh (exit 77:
# skipped); ENV adds to the environment every case gets (the executables under test, the source folder).
function(cdik_node_pytest_cases name_prefix file timeout labels env)
  foreach(case IN LISTS ARGN)
    add_test(NAME ${name_prefix}.${case}
      COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${CMAKE_CURRENT_SOURCE_DIR}/${file}::${case}")
    set_tests_properties(${name_prefix}.${case} PROPERTIES
      SKIP_RETURN_CODE 77
      TIMEOUT ${timeout}
      LABELS "${labels}"
      ENVIRONMENT "${env};CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

set(cdik_node_executables_env
  "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>;CDIK_OPERATOR_EXE=$<TARGET_FILE:cdik-operator>;CDIK_LISTENER_EXE=$<TARGET_FILE:cdik-listener>")

cdik_node_pytest_cases(cdik_node_process test_node_processes.py 90 "integration"
  "${cdik_node_executables_env};CDIK_MAP_PUBLISHER_EXE=$<TARGET_FILE:cdik_node_test_map_publisher>"
  test_commands_at_125_hz
  test_pose_trigger_follows_the_poses
  test_hold_on_missed_deadline_and_resume
  test_every_rejection_is_on_the_status_topic
  test_clean_shutdown_with_final_zero_velocity
  test_stop_during_start_up
  test_bimanual_joint_names_are_unique
  test_octomap_blocking_the_path_changes_the_commands
  test_bad_maps_are_rejected_and_the_previous_map_stays
  test_stale_map_holds_or_keeps_as_configured
  test_realtime_policies_of_the_threads
  test_busy_wait_keeps_both_triggers_running
  test_a_target_out_of_reach_is_reported_and_the_arm_stops
  test_a_blocked_forearm_is_reported_with_its_pair
  test_the_start_up_ik_chooses_the_branch_that_keeps_the_clearance)

# The node's runtime parameters (test_node_parameters.py): the real node against cdik-param, the concurrent
# test clients of components/parameters and a Cyclone DDS peer (cyclone_peer.py); DDS domains 130..159.
cdik_node_pytest_cases(cdik_node_parameters test_node_parameters.py 180 "integration;parameters"
  "${cdik_node_executables_env};CDIK_PARAM_EXE=$<TARGET_FILE:cdik-param>;CDIK_PARAM_TEST_CLIENT_EXE=$<TARGET_FILE:cdik_param_test_client>"
  test_clearance_change_settles_within_the_horizon
  test_every_rejection_keeps_the_old_value_and_reaches_the_status
  test_concurrent_clients_get_their_own_replies
  test_parameter_events_and_the_parameter_topic
  test_cdik_param_commands_against_the_node
  test_node_is_cdik_in_ros_discovery_info)
