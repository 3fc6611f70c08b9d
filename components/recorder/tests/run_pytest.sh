#!/usr/bin/env bash
# Runs one recorder pytest case with the project's venv. Exit 77 (ctest: skipped) when the venv lacks what the
# recorder needs (cyclonedds, mcap, mcap-ros2-support: deploy/install-deps.sh installs them) or when every
# selected test skipped (pytest says why).
#   run_pytest.sh <venv> <test file[::case]>
set -uo pipefail
venv="$1"
selector="$2"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import pytest, cyclonedds, mcap, mcap_ros2, yaml" 2>/dev/null; then
  echo "SKIP: no python with pytest, cyclonedds, mcap and mcap-ros2-support at $python (deploy/install-deps.sh)"
  exit 77
fi
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
"$python" -m pytest -q -s -rs -p no:cacheprovider "$selector" 2>&1 | tee "$log"
code=${PIPESTATUS[0]}
if [[ $code -eq 0 ]] && grep -Eq '^[0-9]+ skipped' "$log" && ! grep -Eq '[0-9]+ passed' "$log"; then
  echo "SKIP: every selected test skipped (reasons above)"
  exit 77
fi
exit "$code"
