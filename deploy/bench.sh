#!/usr/bin/env bash
# Benchmarks and soaks (not part of deploy/test.sh): prints the figures the issues' acceptance points ask for.
#   deploy/bench.sh [build_dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$root/build}"
[ -x "$build_dir/components/tools/cdik_bench_cycle" ] && [ -x "$build_dir/components/core/cdik-distance-check" ] || "$root/deploy/build.sh" "$build_dir"
echo "=== Table I (embedded meshes)"
"$build_dir/components/tools/cdik-table1"
if [ -d "$root/../shared/data/ur_description" ]; then
  echo "=== Table I (real UR10e meshes from ../shared)"
  "$build_dir/components/tools/cdik-table1" --real-meshes "$root/../shared/data"
fi
echo "=== distance kernel vs. the reference, 1,000,000 random and adversarial pairs of each kind (~10 min on 2 cores)"
"$build_dir/components/core/cdik-distance-check" --pairs 1000000
echo "=== step() cycle time"
"$build_dir/components/tools/cdik_bench_cycle" --benchmark_counters_tabular=true
if [ -x "$build_dir/components/node/cdik-latency-bench" ]; then
  # Issue 5: the node's added latency against the plain ping-pong floor (several runs: the host is shared), with
  # the loop SCHED_FIFO + mlockall (as a real-time deployment runs it), then the 60 s soak with 1 MiB maps.
  for run in 1 2 3; do
    echo "=== node latency vs. floor, run $run (cdik_participant, loop SCHED_FIFO, defaults)"
    "$build_dir/components/node/cdik-latency-bench" --seconds 20 --node-realtime --domain $((232 - run % 2))
  done
  # The low-latency settings of a pose-triggered node (README "Latency"): the loop pinned and busy-polling
  # 500 us around each pose's due time.
  for run in 1 2 3; do
    echo "=== node latency vs. floor, run $run (loop SCHED_FIFO, loop.cpu 1, loop.busy_wait 500 us)"
    "$build_dir/components/node/cdik-latency-bench" --seconds 20 --node-realtime --node-loop-cpu 1 \
      --node-busy-wait 0.0005 --domain $((232 - run % 2))
  done
  echo "=== node soak: 60 s at 125 Hz, 1 MiB OctoMaps at 10 Hz (loop SCHED_FIFO)"
  CDIK_SOAK_ARGS="loop: {sched_fifo: true, sched_priority: 80, mlockall: true}" "$root/deploy/soak.sh" "$build_dir" 60
fi
