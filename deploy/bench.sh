#!/usr/bin/env bash
# Benchmarks and soaks (not part of deploy/test.sh): prints the figures the issues' acceptance points ask for.
#   deploy/bench.sh [build_dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$root/build}"
[ -x "$build_dir/components/tools/cdik_bench_cycle" ] || "$root/deploy/build.sh" "$build_dir"
echo "=== Table I (embedded meshes)"
"$build_dir/components/tools/cdik-table1"
if [ -d "$root/../shared/data/ur_description" ]; then
  echo "=== Table I (real UR10e meshes from ../shared)"
  "$build_dir/components/tools/cdik-table1" --real-meshes "$root/../shared/data"
fi
echo "=== step() cycle time"
"$build_dir/components/tools/cdik_bench_cycle" --benchmark_counters_tabular=true
