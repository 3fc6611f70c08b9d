#!/usr/bin/env bash
# Runs pytest cases against real ROS 2 (tests/ros2/ros2_support.py) with the project's venv, inside a network and
# mount namespace of their own (root): only a loopback interface, with MULTICAST on as on a normal host, and a
# private tmpfs on /dev/shm. So two ctest cases never discover each other's participants, never reach the host's
# network, and Fast DDS shared-memory segments of one case never meet another's (nor outlive it).
#   run_ros2_pytest.sh <venv> <test file[::case]> [more pytest arguments]
# Exit 77 (ctest: skipped) with a SKIP: line when the venv has no pytest or when every selected test skipped.
# Where unshare is not permitted (no root / CAP_SYS_ADMIN) the cases run without isolation, and say so.
set -uo pipefail

# The second pass is told by its first argument, not by the environment: an inherited variable must never make
# this script mount over the host's /dev/shm.
if [[ "${1:-}" != "--inside-namespaces" ]]; then
  # First pass, in the caller's namespaces: check the venv, then re-run this script inside new namespaces.
  venv="$1"
  if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import pytest" 2>/dev/null; then
    echo "SKIP: no python with pytest at $venv/bin/python (deploy/install-deps.sh builds the venv)"
    exit 77
  fi
  # The new mount tree is private (no propagation): the tmpfs below stays in the namespace.
  if unshare --net --mount --propagation private true 2>/dev/null; then
    exec unshare --net --mount --propagation private -- bash "$0" --inside-namespaces "$@"
  fi
  echo "NOTE: cannot create network/mount namespaces here (unshare needs root or CAP_SYS_ADMIN):" \
       "running WITHOUT isolation, on the host's network and /dev/shm"
  export CDIK_ROS2_ISOLATION=none
else
  shift
  # Second pass, inside the namespaces. A failure here is the harness's, not the test's: stop loudly.
  setup() { "$@" || { echo "run_ros2_pytest.sh: namespace set-up failed: $*" >&2; exit 1; }; }
  setup mount -t tmpfs -o size=256m,mode=1777 cdik_ros2_shm /dev/shm
  setup ip link set lo up
  setup ip link set lo multicast on
  # MULTICAST on lo is needed (without it a Cyclone talker was not discovered by a Fast DDS listener). The route
  # gives multicast sends the way out a host's default route gives them; the cases passed without it too.
  setup ip route add 224.0.0.0/4 dev lo
  export CDIK_ROS2_ISOLATION=netns  # for ros2_support.isolation()
fi

venv="$1"
selector="$2"
shift 2
report="$(mktemp)"
trap 'rm -f "$report"' EXIT
"$venv/bin/python" -m pytest -q -s -rs -p no:cacheprovider --junit-xml="$report" "$selector" "$@"
code=$?
# Exit 0 and nothing run but skips: report it to ctest as skipped. The counts come from pytest's own JUnit report
# rather than from its console summary.
if [[ $code -eq 0 ]] && "$venv/bin/python" - "$report" <<'EOF'
import sys
import xml.etree.ElementTree as ET
suite = ET.parse(sys.argv[1]).getroot()
suite = suite if suite.tag == "testsuite" else suite.find("testsuite")
tests, skipped = int(suite.get("tests", 0)), int(suite.get("skipped", 0))
sys.exit(0 if tests > 0 and skipped == tests else 1)
EOF
then
  echo "SKIP: every selected test skipped (reasons above)"
  exit 77
fi
exit "$code"
