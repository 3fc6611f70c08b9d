# The DDS Security keystore (deploy/security/cdik-keystore.sh, issue 14): layout, certificates, signatures, the
# Fast DDS 2.9.1 XSDs (from CDIK_SHARED_DIR; skipped without them), the teleoperation grants, and Fast DDS itself
# creating a secured participant from each enclave (fast-discovery-server; skipped when not installed). No build
# products needed. One ctest per pytest case, run from the project's venv (exit 77, skipped, without it).
# Registered from tests/CMakeLists.txt with add_subdirectory(security).

set(cdik_security_test "${CMAKE_CURRENT_SOURCE_DIR}/test_keystore.py")
foreach(case IN ITEMS
    test_layout_is_sros2s
    test_certificates_chain_to_the_ca
    test_signatures_verify_and_match_the_xml
    test_xml_validates_against_fastdds_2_9_1_xsd
    test_bench_role_measures_the_secured_floor
    test_check_subcommand_accepts_a_good_keystore
    test_create_again_changes_nothing_and_force_renews
    test_expired_and_wrong_ca_identities
    test_errors_name_the_reason
    test_only_the_operator_publishes_target_poses
    test_only_the_supervisor_sets_parameters
    test_cdik_serves_and_publishes
    test_perception_publishes_maps
    test_everyone_reads_commands_status_and_is_a_ros_node
    test_governance
    test_fastdds_creates_secured_participants)
  add_test(NAME security.keystore.${case}
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${cdik_security_test}::${case}")
  set_tests_properties(security.keystore.${case} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 120
    LABELS "unit;security"
    ENVIRONMENT "CDIK_SHARED_DIR=${CDIK_SHARED_DIR};CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()

if(CDIK_BUILD_NODE)
  # The secured node against the project's tools with enclaves: who sees and moves it, no plaintext pose on the wire,
  # the start-up refusals (test_secured_node.py; the interop suite's executables, cdik-param; domains 218..219 and 160..161).
  set(cdik_secured_node_test "${CMAKE_CURRENT_SOURCE_DIR}/test_secured_node.py")
  foreach(case IN ITEMS
      test_only_authenticated_participants_see_or_move_the_node
      test_an_enclave_without_the_pose_permission_is_refused
      test_only_the_supervisor_sets_parameters
      test_no_plaintext_pose_on_the_wire_when_secured
      test_an_unusable_enclave_stops_the_node_with_the_reason)
    add_test(NAME security.node.${case}
      COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${cdik_secured_node_test}::${case}" "pytest,cyclonedds")
    set_tests_properties(security.node.${case} PROPERTIES
      SKIP_RETURN_CODE 77
      TIMEOUT 180
      LABELS "integration;security"
      ENVIRONMENT "CDIK_SHARED_DIR=${CDIK_SHARED_DIR};CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>;CDIK_OPERATOR_EXE=$<TARGET_FILE:cdik-operator>;CDIK_LISTENER_EXE=$<TARGET_FILE:cdik-listener>;CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>;CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>;CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>;CDIK_PARAM_EXE=$<TARGET_FILE:cdik-param>")
  endforeach()
endif()
