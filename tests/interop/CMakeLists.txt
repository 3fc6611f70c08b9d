# The interop suite (issue 7): Python ROS 2-style nodes on Cyclone DDS (the DDS of rmw_cyclonedds) against the
# real cdik_node, on one host and across network namespaces joined by a veth pair; the project's C++ tools via a
# Fast DDS discovery server; and the wire check. pytest from the project's venv, one ctest per case; a case that
# the environment cannot run (no venv, no network namespaces, no ../shared map) exits 77 (ctest: skipped) and
# says why.

# The obstacle node's small map: the ur10e_box box as an OctoMap .bt file (built with octomap, as the obstacle
# component's tests build theirs).
add_executable(cdik_interop_box_octomap tools/write_box_octomap.cpp)
cdik_strict_warnings(cdik_interop_box_octomap)
target_include_directories(cdik_interop_box_octomap PRIVATE "${PROJECT_SOURCE_DIR}/components/obstacles/tests")
target_link_libraries(cdik_interop_box_octomap PRIVATE cdik_obstacles CLI11::CLI11)

# The scenarios' witness of host stalls (a top-priority thread per CPU timing its own wakes): what tells a late
# command of the host's from one of cdik's.
add_executable(cdik_interop_stall_probe tools/stall_probe.cpp)
cdik_strict_warnings(cdik_interop_stall_probe)
target_link_libraries(cdik_interop_stall_probe PRIVATE CLI11::CLI11 Threads::Threads)

set(cdik_interop_env
  "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>"
  "CDIK_OPERATOR_EXE=$<TARGET_FILE:cdik-operator>"
  "CDIK_LISTENER_EXE=$<TARGET_FILE:cdik-listener>"
  "CDIK_CIRCUMNAVIGATION_EXE=$<TARGET_FILE:cdik-circumnavigation>"
  "CDIK_BOX_OCTOMAP_EXE=$<TARGET_FILE:cdik_interop_box_octomap>"
  "CDIK_MEASURE_EXE=$<TARGET_FILE:cdik-measure>"
  "CDIK_STALL_PROBE_EXE=$<TARGET_FILE:cdik_interop_stall_probe>"
  "CDIK_FRAMES_EXE=$<TARGET_FILE:cdik-frames>"
  "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}")

# file::case, ctest name suffix. The scenario cases each run the node, five Python nodes and a 12 s trajectory;
# they take one lock so that two of them never share the two cores at once.
set(cdik_interop_cases
  "test_types_match_idl.py|types_match_idl|"
  "test_wire.py::test_wire_bytes_equal_python_encoding|wire_bytes|"
  "test_visual.py::test_visual_topics_decode_and_match_the_core|visual_topics|"
  "test_visual.py::test_markers_in_humbles_layout_for_a_humble_system|visual_markers_humble|"
  "test_scenario.py::test_same_host|scenario_same_host|scenario"
  "test_scenario.py::test_real_octomap_geb079|real_octomap_geb079|scenario"
  "test_across_hosts.py::test_multicast_discovery|across_hosts_multicast|scenario"
  "test_across_hosts.py::test_unicast_peer_lists|across_hosts_unicast_peers|scenario"
  "test_across_hosts.py::test_fast_dds_discovery_server|across_hosts_discovery_server|scenario")
foreach(entry IN LISTS cdik_interop_cases)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 selector)
  list(GET fields 1 name)
  list(GET fields 2 lock)
  add_test(NAME cdik_interop.${name}
    COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${CMAKE_CURRENT_SOURCE_DIR}/${selector}" "pytest,cyclonedds")
  set_tests_properties(cdik_interop.${name} PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 150
    LABELS "integration;interop"
    ENVIRONMENT "${cdik_interop_env}")
  if(lock)
    set_tests_properties(cdik_interop.${name} PROPERTIES RESOURCE_LOCK cdik_interop_${lock})
  endif()
endforeach()
