#!/usr/bin/env bash
# The node's soak (issue 5 acceptance; not part of deploy/test.sh): cdik_node at 125 Hz (timer loop) for 60 s with
# the scripted operator driving the circumnavigation (repeated) and 1 MiB OctoMaps at 10 Hz, all on this host
# (shared memory + UDP loopback, the default participant profile), as separate processes on one domain. Prints
# the figures: command deadline misses at the listener and what the node's own timing log says of each (cdik's
# overrun or a host stall), loop wake-up jitter p99, write -> first use of every map, the node's CPU share.
#   deploy/soak.sh [build_dir] [seconds]     (env CDIK_SOAK_DIR: where the logs go; CDIK_SOAK_ARGS: extra
#                                             node config YAML, e.g. "loop: {sched_fifo: true}")
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$root/build}"
seconds="${2:-60}"
node_dir="$build_dir/components/node"
for exe in cdik_node cdik-operator cdik-listener tests/cdik_node_test_map_publisher; do
  [ -x "$node_dir/$exe" ] || { echo "soak: $node_dir/$exe missing (build the node with tests)" >&2; exit 2; }
done
out="${CDIK_SOAK_DIR:-$build_dir/soak}"
mkdir -p "$out"
python="${CDIK_VENV:-$root/.venv}/bin/python"
[ -x "$python" ] || python=python3
domain=$((230 + $$ % 2))  # outside every test's range (10..229)

# The operator's path: the circumnavigation (28 s) played back to back for the whole soak.
"$build_dir/components/tools/cdik-circumnavigation" --out "$out/once.csv" >/dev/null
awk -F, -v reps=$(( seconds / 28 + 2 )) 'NR == 1 { print; next } { rows[++n] = $0; t[n] = $1 }
  END { span = t[n] + 0.008; for (r = 0; r < reps; ++r) for (i = 1; i <= n; ++i) {
          split(rows[i], f, ","); f[1] = sprintf("%.6f", t[i] + r * span); line = f[1]
          for (k = 2; k <= 9; ++k) line = line "," f[k]; print line } }' "$out/once.csv" >"$out/operator_path.csv"

cat >"$out/cdik.yaml" <<YAML
dds: {domain_id: $domain}
logging: {level: info, timing_csv: $out/timing.csv}
startup: {first_pose_wait: 60}
${CDIK_SOAK_ARGS:-}
YAML

pids=()
cleanup() { for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
"$node_dir/cdik_node" --config "$out/cdik.yaml" >"$out/node.log" 2>&1 &
node_pid=$!
pids+=("$node_pid")
"$node_dir/cdik-listener" --domain "$domain" --duration "$seconds" --summary-json "$out/listener.json" \
  --csv "$out/commands.csv" >"$out/listener.txt" 2>&1 &
listener_pid=$!
pids+=("$listener_pid")
# The maps first (a 4 cm slab the path runs through, padded with voxels 6-16 m away to a 1 MiB payload, as a
# room-sized map from a mapping server), so that the slab is there before the operator drives into it.
"$node_dir/tests/cdik_node_test_map_publisher" --domain "$domain" --box 0.06,-0.68,-0.10,0.24,-0.64,0.02 \
  --resolution 0.02 --pad-bytes 1048576 --count 0 --rate 10 --duration $((seconds + 15)) >"$out/maps.txt" 2>&1 &
maps_pid=$!
pids+=("$maps_pid")
until grep -q "writing" "$out/maps.txt" 2>/dev/null; do
  sleep 0.1
  kill -0 "$maps_pid" 2>/dev/null || { echo "soak: the map publisher exited" >&2; cat "$out/maps.txt" >&2; exit 1; }
done
sleep 1
"$node_dir/cdik-operator" --domain "$domain" --trajectory "$out/operator_path.csv" --duration $((seconds + 8)) \
  >"$out/operator.txt" 2>&1 &
pids+=($!)
until grep -q "loop running" "$out/node.log" 2>/dev/null; do
  sleep 0.1
  kill -0 "$node_pid" 2>/dev/null || { echo "soak: the node exited" >&2; cat "$out/node.log" >&2; exit 1; }
done
# CPU of the node over the measured span (utime + stime from /proc/<pid>/stat, fields 14 and 15).
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$node_pid/stat"; }
sleep 2
ticks0=$(cpu_ticks)
t0=$(date +%s.%N)
wait "$listener_pid" || { echo "soak: the listener failed" >&2; cat "$out/listener.txt" >&2; exit 1; }
ticks1=$(cpu_ticks)
t1=$(date +%s.%N)
# Where the node's CPU went, per thread (since its start; ticks of 1/CLK_TCK s).
for task in /proc/"$node_pid"/task/*; do
  echo "$(cat "$task/comm") $(awk '{ print $14 + $15 }' "$task/stat")"
done | sort | awk '{ ticks[$1] += $2; n[$1]++ } END { for (c in ticks) printf "%s(x%d)=%d ", c, n[c], ticks[c] }' \
  >"$out/threads.txt"
kill -INT "$node_pid"
wait "$node_pid" || true
cleanup
trap - EXIT
cat "$out/maps.txt"
"$python" "$root/deploy/soak_report.py" --out "$out" --cpu-ticks "$ticks0" "$ticks1" --wall "$t0" "$t1" \
  --clk-tck "$(getconf CLK_TCK)"
echo "  node CPU ticks per thread since its start (1/$(getconf CLK_TCK) s): $(cat "$out/threads.txt")"
