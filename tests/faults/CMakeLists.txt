# Faults and bad input (issue 15): the bad-input corpus (bad_input_corpus.py) against the real node, one table-driven
# test for the DDS inputs and one case per config class, plus the README table's check. The interop suite's
# executables; DDS domain 165. Registered from tests/CMakeLists.txt with add_subdirectory(faults).

set(cdik_corpus_test "${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input_corpus.py")
foreach(case IN ITEMS test_the_readme_table_is_the_corpus test_every_bad_input_gets_its_diagnostic
    test_every_bad_config_is_refused_at_start_up test_the_documented_example_is_valid)
  add_test(NAME faults.corpus.${case}
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${cdik_corpus_test}::${case}"
            "pytest,cyclonedds")
  set_tests_properties(faults.corpus.${case} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 240
    LABELS "integration;faults"
    ENVIRONMENT "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>;CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>;CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>;CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>;CDIK_MAP_PUBLISHER_EXE=$<TARGET_FILE:cdik_node_test_map_publisher>")
endforeach()

# Faults injected while an operator streams (test_faults.py): DDS domains 166..172.
set(cdik_faults_test "${CMAKE_CURRENT_SOURCE_DIR}/test_faults.py")
foreach(case IN ITEMS test_a_second_operator_is_refused_until_the_first_falls_silent
    test_kill_9_of_the_operator_holds_within_a_deadline_and_resumes test_100_hz_parameter_spam_leaves_the_loop_unaffected
    test_a_cpu_hog_on_both_cores_never_makes_a_command_unsafe test_kill_9_of_the_obstacle_publisher_holds_as_configured
    test_kill_9_of_the_node_restarts_from_the_measured_state test_a_network_partition_holds_and_heals)
  add_test(NAME faults.${case}
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${cdik_faults_test}::${case}"
            "pytest,cyclonedds")
  set_tests_properties(faults.${case} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 180
    LABELS "integration;faults"
    ENVIRONMENT "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>;CDIK_OPERATOR_EXE=$<TARGET_FILE:cdik-operator>;CDIK_LISTENER_EXE=$<TARGET_FILE:cdik-listener>;CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>;CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>;CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>;CDIK_MAP_PUBLISHER_EXE=$<TARGET_FILE:cdik_node_test_map_publisher>")
endforeach()
