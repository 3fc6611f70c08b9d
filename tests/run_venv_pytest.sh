#!/usr/bin/env bash
# Runs pytest cases with the project's venv, for every Python test ctest registers (node, interop, security,
# recorder, viewer). Exit 77 (ctest: skipped, SKIP_RETURN_CODE 77) when the venv cannot import what the case
# needs, when a command it needs is not installed, or when every selected test skipped (pytest says why).
#   run_venv_pytest.sh <venv> <test file[::case]> [modules, comma-separated; default pytest] [command]
set -uo pipefail
venv="$1"
selector="$2"
modules="${3:-pytest}"
command_needed="${4:-}"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import ${modules}" 2>/dev/null; then
  echo "SKIP: no python that imports ${modules} at $python (deploy/install-deps.sh installs deploy/requirements.txt)"
  exit 77
fi
if [[ -n "$command_needed" ]] && ! command -v "$command_needed" >/dev/null 2>&1; then
  echo "SKIP: no $command_needed (deploy/install-deps.sh installs it)"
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
