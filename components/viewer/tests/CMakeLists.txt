# The viewer's tests, pytest from the project's venv (tests/run_venv_pytest.sh: exit 77, skipped, without the venv or,
# for the browser case, Debian's chromium). model: no DDS, no browser. view_in_chromium: cdik_node +
# cdik-operator + cdik-view on DDS domain 216 (its own; Cyclone's port mapping ends at 232), photographed twice in
# headless chromium; the screenshots are kept in build/tests-artifacts/viewer/.
set(cdik_viewer_test_env
  "CDIK_NODE_EXE=$<TARGET_FILE:cdik_node>"
  "CDIK_OPERATOR_EXE=$<TARGET_FILE:cdik-operator>"
  "CDIK_VIEW_BIN=${CMAKE_CURRENT_BINARY_DIR}/../bin/cdik-view"
  "CDIK_VIEW_ARTIFACTS=${PROJECT_BINARY_DIR}/tests-artifacts/viewer"
  "CDIK_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}")

add_test(NAME cdik_viewer.model
  COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${CMAKE_CURRENT_SOURCE_DIR}/test_model.py"
          "pytest,cyclonedds,viser,trimesh,PIL,websockets")
set_tests_properties(cdik_viewer.model PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 60 LABELS "unit;viewer" ENVIRONMENT "${cdik_viewer_test_env}")

add_test(NAME cdik_viewer.view_in_chromium
  COMMAND bash "${PROJECT_SOURCE_DIR}/tests/run_venv_pytest.sh" "${CDIK_VENV}" "${CMAKE_CURRENT_SOURCE_DIR}/test_view_in_chromium.py"
          "pytest,cyclonedds,viser,trimesh,PIL,websockets" chromium)
set_tests_properties(cdik_viewer.view_in_chromium PROPERTIES
  SKIP_RETURN_CODE 77
  TIMEOUT 120
  LABELS "integration;viewer"
  # The node and chromium's software WebGL want the cores: not beside the interop scenarios.
  RESOURCE_LOCK cdik_interop_scenario
  ENVIRONMENT "${cdik_viewer_test_env}")
