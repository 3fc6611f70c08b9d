#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs cdik on the embedded default scene (ur10e_box):
# the paper's obstacle circumnavigation tracked offline by the real-time step() (Table I figures), then live:
# the DDS node with the scripted operator and the command listener as separate processes, and their summary
# (cycles, deadline misses, tracking error, minimum distance).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
build_dir="${CDIK_BUILD_DIR:-$root/build}"
"$root/deploy/build.sh" "$build_dir"
out_dir="${CDIK_OUT_DIR:-$build_dir/demo}"
mkdir -p "$out_dir"
echo "=== Table I on ur10e_box (reference, tracked CSVs in $out_dir)"
"$build_dir/components/tools/cdik-table1" --clearances 5,10,15 --out-dir "$out_dir"

# The DDS node on the same scene, live: cdik_node, the scripted operator (the circumnavigation at 125 Hz) and
# the command listener as three separate processes on a domain of their own, for about 10 s.
echo
echo "=== The cdik DDS node on ur10e_box: node + scripted operator + listener (separate processes, ~10 s)"
node_dir="$build_dir/components/node"
domain=$((100 + $$ % 100))
node_pid=""
operator_pid=""
listener_pid=""
view_pid=""
stop_demo_processes() {
  for pid in $operator_pid $listener_pid $node_pid $view_pid; do
    if kill -0 "$pid" 2>/dev/null; then kill -TERM "$pid" 2>/dev/null || true; fi
  done
  for pid in $operator_pid $listener_pid $node_pid $view_pid; do wait "$pid" 2>/dev/null || true; done
}
trap stop_demo_processes EXIT
# The defaults plus the visual topics, and cdik-view beside the node: the live 3D view (README "Live view").
echo 'visual: {enabled: true}' >"$out_dir/node.yaml"
"$node_dir/cdik_node" --config "$out_dir/node.yaml" --domain "$domain" >"$out_dir/node.log" 2>&1 &
node_pid=$!
"$build_dir/components/viewer/bin/cdik-view" --domain "$domain" --port "${CDIK_VIEW_PORT:-8080}" \
  >"$out_dir/view.log" 2>&1 &
view_pid=$!
for _ in $(seq 50); do grep -q "cdik-view: open" "$out_dir/view.log" 2>/dev/null && break; sleep 0.2; done
grep -h "cdik-view: open" "$out_dir/view.log" | sed 's/^/  live view: /' || echo "  (no live view: $out_dir/view.log)"
"$node_dir/cdik-listener" --domain "$domain" --duration 10 --csv "$out_dir/commands.csv" \
  --summary-json "$out_dir/listener.json" >"$out_dir/listener.txt" 2>&1 &
listener_pid=$!
"$node_dir/cdik-operator" --domain "$domain" --duration 11 >"$out_dir/operator.txt" 2>&1 &
operator_pid=$!
listener_status=0
wait "$listener_pid" || listener_status=$?
listener_pid=""
wait "$operator_pid" || true
operator_pid=""
kill -INT "$node_pid"
node_status=0
wait "$node_pid" || node_status=$?
node_pid=""
kill -TERM "$view_pid" 2>/dev/null || true
wait "$view_pid" 2>/dev/null || true
view_pid=""
trap - EXIT
cat "$out_dir/operator.txt"
cat "$out_dir/listener.txt"
echo "  (node log: $out_dir/node.log; commands: $out_dir/commands.csv; summary: $out_dir/listener.json)"
# The node starts settled at the clearance (startup_settle.hpp) and keeps it from its first cycle on: the
# summary's minimum distance must stay within 0.3 mm of ur10e_box's 10 mm clearance.
distance_ok=0
python3 - "$out_dir/listener.json" <<'PY' || distance_ok=$?
import json, sys
summary = json.load(open(sys.argv[1]))
clearance_mm, tolerance_mm = 10.0, 0.3
distance_mm = summary["min_distance_m"] * 1e3
ok = distance_mm >= clearance_mm - tolerance_mm
print(f"  minimum distance {distance_mm:.2f} mm over the run, from the first cycle (clearance {clearance_mm:.1f} mm, "
      f"bound {clearance_mm - tolerance_mm:.1f} mm): {'ok' if ok else 'BELOW THE BOUND'}")
sys.exit(0 if ok else 1)
PY
if [[ $listener_status -ne 0 || $node_status -ne 0 || $distance_ok -ne 0 ]]; then
  echo "demo: the listener exited with $listener_status, the node with $node_status, the distance check with $distance_ok" >&2
  tail -20 "$out_dir/node.log" >&2
  exit 1
fi
