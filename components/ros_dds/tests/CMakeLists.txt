# cdik_ros_dds tests: names, GUIDs, the graph layouts, the service payload layouts, the UDP locator selection and
# the SEDP heartbeat repeats in one process; the type hashes against ROS 2 Jazzy's own (../shared, skipped when absent).
cdik_add_gtest(cdik_ros_dds_tests
  SOURCES test_names.cpp test_raw_payload.cpp test_node_graph.cpp test_unicast_udp_transport.cpp
    test_sedp_heartbeat_repeater.cpp test_security.cpp test_tolerant_type_support.cpp
  LIBS cdik_ros_dds
  LABELS ros_dds)

if(EXISTS "${CDIK_VENV}/bin/python")
  add_test(NAME cdik_ros_dds_type_hashes
    COMMAND bash "${PROJECT_SOURCE_DIR}/components/ros_dds/type_hash/tests/run_test.sh" "${CDIK_VENV}")
  set_tests_properties(cdik_ros_dds_type_hashes PROPERTIES
    LABELS "unit;ros_dds" TIMEOUT 120 SKIP_RETURN_CODE 77
    ENVIRONMENT "CDIK_SHARED_DIR=${CDIK_SHARED_DIR};CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
