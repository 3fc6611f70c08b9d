# The recorder's tests: pytest from the project's venv (tests/run_venv_pytest.sh: exit 77, skipped, without it). DDS
# domains 230..232 are theirs (Cyclone's default port mapping ends at domain 232): 230 the live recording, 231
# the replay, 232 the offline conversion's read-back (no DDS) and the unit cases (none on the wire).
set(cdik_recorder_test_env
  "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>"
  "CDIK_TRACK_EXE=$<TARGET_FILE:cdik-track>"
  "CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>"
  "CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>"
  "CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>"
  "CDIK_RECORDER_BIN=${CMAKE_CURRENT_BINARY_DIR}/../bin"
  "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}"
  "CDIK_BUILD_DIR=${PROJECT_BINARY_DIR}")

# file::case|ctest name|timeout|labels|lock. The live recording runs the node and five Python processes for 60 s
# on two cores: it takes the interop scenarios' lock so that no scenario shares the cores with it.
set(cdik_recorder_cases
  "test_model.py|model|60|unit|"
  "test_schemas_match_ros2.py|schemas_match_ros2|300|integration|"
  "test_record_live_node.py|record_live_node_60s|200|integration,interop|scenario"
  "test_replay.py|replay|120|integration,interop|"
  "test_track_to_mcap.py|track_to_mcap|120|integration|")
foreach(entry IN LISTS cdik_recorder_cases)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 selector)
  list(GET fields 1 name)
  list(GET fields 2 timeout)
  list(GET fields 3 labels)
  list(GET fields 4 lock)
  string(REPLACE "," ";" labels "${labels}")
  add_test(NAME cdik_recorder.${name}
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${CMAKE_CURRENT_SOURCE_DIR}/${selector}"
            "pytest,cyclonedds,mcap,mcap_ros2,yaml")
  set_tests_properties(cdik_recorder.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT ${timeout}
    LABELS "${labels};recorder"
    ENVIRONMENT "${cdik_recorder_test_env}")
  if(lock)
    set_tests_properties(cdik_recorder.${name} PROPERTIES RESOURCE_LOCK cdik_interop_${lock})
  endif()
endforeach()
