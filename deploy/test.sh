#!/usr/bin/env bash
# The one test command: installs what is missing, builds, runs every test (unit, integration, interop,
# the find_package check). Exits non-zero on any failure. Benchmarks and soaks are separate
# (deploy/bench.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
build_dir="${CDIK_BUILD_DIR:-$root/build}"
mkdir -p "$(dirname "$build_dir")"
"$root/deploy/build.sh" "$build_dir" -DCDIK_FUZZ=ON
ctest --test-dir "$build_dir" --output-on-failure -j "${CDIK_TEST_JOBS:-2}" --timeout 600 -LE benchmark
