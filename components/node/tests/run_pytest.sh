#!/usr/bin/env bash
# Runs one pytest case with the project's venv; exits 77 (ctest: skipped) when the venv or pytest is missing.
#   run_pytest.sh <venv> <test file> <case>
set -uo pipefail
venv="$1"
file="$2"
case_name="$3"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import pytest" 2>/dev/null; then
  echo "SKIP: no python with pytest at $python"
  exit 77
fi
exec "$python" -m pytest -q -p no:cacheprovider "$file::$case_name"
