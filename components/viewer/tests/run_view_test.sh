#!/usr/bin/env bash
# Runs the viewer's pytest case with the project's venv. Exit 77 (ctest: skipped) when the venv lacks what the
# viewer needs (viser, trimesh, cyclonedds, pytest: deploy/install-deps.sh installs them), with --browser when
# Debian's chromium is missing, or when every selected test skipped (pytest says why).
#   run_view_test.sh <venv> <test file[::case]> [--browser]
set -uo pipefail
venv="$1"
selector="$2"
needs_browser="${3:-}"
python="$venv/bin/python"
if [[ ! -x "$python" ]] || ! "$python" -c "import pytest, cyclonedds, viser, trimesh, PIL, websockets" 2>/dev/null; then
  echo "SKIP: no python with pytest, cyclonedds, viser and trimesh at $python (deploy/install-deps.sh)"
  exit 77
fi
if [[ "$needs_browser" == "--browser" ]] && ! command -v chromium >/dev/null 2>&1; then
  echo "SKIP: no chromium (Debian's; deploy/install-deps.sh installs it)"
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
