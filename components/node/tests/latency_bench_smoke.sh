#!/usr/bin/env bash
# Smoke test of cdik-latency-bench (the benchmark itself runs in deploy/bench.sh, not in the test suite): one
# second of both streams with the node's busy-wait path on, so that the benchmark and loop.busy_wait keep
# working. Checks that both streams were measured, not how fast they were (timing belongs to the benchmark).
#   latency_bench_smoke.sh BENCH_EXE OUT_DIR
set -euo pipefail
bench="$1"
out="$2/latency_bench_smoke.json"
mkdir -p "$2"
# Domain 9: below every test's range (10..229), and no other test runs the benchmark's topics.
"$bench" --domain 9 --seconds 1 --node-busy-wait 0.0003 --summary-json "$out"
python3 - "$out" <<'PY'
import json, math, sys
figures = json.load(open(sys.argv[1]))
samples = figures["samples"]
for stream in ("floor", "node"):
    count = figures[f"{stream}_count"]
    assert count >= 0.9 * samples, f"{stream}: {count} of {samples} samples measured: {figures}"
    for key in ("p50_us", "p99_us"):
        value = figures[f"{stream}_{key}"]
        assert math.isfinite(value) and value > 0, f"{stream}_{key} = {value}: {figures}"
assert figures["node_busy_wait_s"] == 0.0003, figures
print("latency bench smoke: ok", {k: figures[k] for k in ("floor_count", "node_count", "floor_p50_us", "node_p50_us")})
PY
