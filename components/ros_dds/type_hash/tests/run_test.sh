#!/usr/bin/env bash
# Runs the type hash tests with the project's venv (deploy/install-deps.sh makes it); exits 77 (ctest: skipped)
# when there is no python with pytest. The Jazzy comparison skips itself when ../shared is absent.
#   run_test.sh [venv]          (default: <repo>/.venv; CDIK_SHARED_DIR overrides <repo>/../shared)
#
# ctest, in the CMakeLists.txt that owns components/ros_dds:
#   add_test(NAME cdik_ros_dds_type_hashes
#     COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/type_hash/tests/run_test.sh" "${CDIK_VENV}")
#   set_tests_properties(cdik_ros_dds_type_hashes PROPERTIES
#     LABELS "unit;ros_dds" SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "CDIK_SHARED_DIR=${CDIK_SHARED_DIR}")
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
venv="${1:-$here/../../../../.venv}"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import pytest" 2>/dev/null; then
  echo "SKIP: no python with pytest at $python"
  exit 77
fi
# No .pytest_cache or __pycache__ in the source tree.
export PYTHONDONTWRITEBYTECODE=1
exec "$python" -m pytest -q -rs --tb=short -p no:cacheprovider "$here/test_type_hashes.py"
