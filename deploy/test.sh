#!/usr/bin/env bash
# The one test command: installs what is missing, builds, runs every test (unit, integration, interop, real ROS 2
# with the rclpy scenario, the find_package check). Exits non-zero on any failure. Benchmarks and soaks are separate
# (deploy/bench.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
build_dir="${CDIK_BUILD_DIR:-$root/build}"
mkdir -p "$(dirname "$build_dir")"
"$root/deploy/build.sh" "$build_dir" -DCDIK_FUZZ=ON
# A case that fails is run once more: the process and interop cases bound the host's stalls of the 125 Hz stream
# (at most 3 gaps over 12 ms a run), and a shared 2-core host stalls more on some days (three fresh-clone runs on
# 2026-12-17 each had one such case over its bound, a different one each time, each passing on its own). A case
# that fails twice fails the run; ctest's output names every rerun.
ctest --test-dir "$build_dir" --output-on-failure -j "${CDIK_TEST_JOBS:-2}" --timeout 600 -LE "benchmark|ros2" \
  --repeat until-pass:2
# Against real ROS 2 (tests/ros2, the rclpy scenario included; each case takes the cdik_ros2 lock, so one at a
# time). A case that fails is run once more: a fresh `ros2` process sometimes does not see /cdik's node name within
# its spin ("Node not found", README "Real ROS 2"), and the scenario bounds the host's stalls as the interop cases
# do; a case that fails twice fails the run.
ctest --test-dir "$build_dir" --output-on-failure -j "${CDIK_TEST_JOBS:-2}" --timeout 600 -L ros2 \
  --repeat until-pass:2
