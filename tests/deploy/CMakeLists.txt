# Deployment (issue 15, point 5): the systemd units, the Debian package built from this build folder and run from a
# fresh root, and the node's side of systemd's notify protocol. Exit 77 (skipped) when a tool is missing.
# Registered from tests/CMakeLists.txt with add_subdirectory(deploy).

add_test(NAME deploy.systemd_units_verify
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_systemd_units.sh" "${PROJECT_SOURCE_DIR}" "$<TARGET_FILE:cdik_node>")
set_tests_properties(deploy.systemd_units_verify PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "unit;deploy")

# Builds the package with cpack into a temporary folder: needs every installed target built.
add_test(NAME deploy.debian_package
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_debian_package.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(deploy.debian_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "package;deploy")

add_test(NAME deploy.service_notify
  COMMAND bash -c "command -v python3 >/dev/null || { echo 'SKIP: python3 missing'; exit 77; }; exec python3 \"$0\" \"$1\""
          "${CMAKE_CURRENT_SOURCE_DIR}/test_service_notify.py" "$<TARGET_FILE:cdik_node>")
set_tests_properties(deploy.service_notify PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120 LABELS "integration;deploy")
