#!/usr/bin/env bash
# Runs one interop pytest case with the project's venv. Exit 77 (ctest: skipped) when the venv is missing or
# when every selected test skipped (pytest says why: no network namespaces, no ../shared map, ...).
#   run_interop.sh <venv> <test file[::case]>
set -uo pipefail
venv="$1"
selector="$2"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import pytest, cyclonedds" 2>/dev/null; then
  echo "SKIP: no python with pytest and cyclonedds at $python (deploy/install-deps.sh builds it)"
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
