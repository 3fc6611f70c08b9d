#!/usr/bin/env bash
# The long fuzz run (issue 15): builds the fuzz targets (-DCDIK_FUZZ=ON: the clang sub-build of tests/fuzz and the
# OctoMap decoder's) or reuses them, runs each for [runs] executions (default 10,000,000) from its seeds, two at a
# time (CDIK_FUZZ_PARALLEL), and prints a table per target: executions, exec/s, coverage (libFuzzer's cov and ft),
# findings. Exits non-zero on any finding; the findings and logs stay in <build>/fuzz-runs/<target>/.
#   deploy/fuzz.sh [runs]    (CDIK_BUILD_DIR: the build folder, default build/; CDIK_FUZZ_TARGETS: a subset;
#                             CDIK_FUZZ_MAX_SECONDS: a time cap per target, the run then stops at the cap if sooner)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-10000000}"
build_dir="${CDIK_BUILD_DIR:-$root/build}"
targets="${CDIK_FUZZ_TARGETS:-node_config scene_file scene_urdf pose_validation joint_state_validation parameter_request octomap_decoder}"
parallel="${CDIK_FUZZ_PARALLEL:-$(nproc)}"

mkdir -p "$build_dir"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${CDIK_BUILD_TYPE:-Release}" \
  -DCDIK_VENV="${CDIK_VENV:-$root/.venv}" -DCDIK_FUZZ=ON >"$build_dir.fuzz-configure.log" 2>&1 || {
  cat "$build_dir.fuzz-configure.log"; exit 1; }
cmake --build "$build_dir" --target cdik_fuzz_targets_build cdik_fuzz_octomap_decoder_build cdik-fuzz-seeds

seed_writer="$build_dir/tests/fuzz/cdik-fuzz-seeds"
runner="$root/tests/fuzz/run_fuzz_target.sh"
out="$build_dir/fuzz-runs"
mkdir -p "$out"

run_one() {
  local target="$1" fuzzer="$build_dir/tests/fuzz/targets/cdik_fuzz_$1" options=()
  if [[ -n "${CDIK_FUZZ_MAX_SECONDS:-}" ]]; then options+=(-max_total_time="$CDIK_FUZZ_MAX_SECONDS"); fi
  if [[ "$target" == octomap_decoder ]]; then
    fuzzer="$build_dir/components/obstacles/fuzz/cdik_fuzz_octomap_decoder"
    options+=(-max_len=4096)  # as its test runs it
  fi
  bash "$runner" "$fuzzer" "$seed_writer" "$out/$target" --runs "$runs" "${options[@]}" >"$out/$target.txt"
}

echo "fuzzing ${targets// /, } for $runs executions each, $parallel at a time (logs: $out/<target>/log.txt)"
failed=0
pids=()
names=()
for target in $targets; do
  while [[ $(jobs -rp | wc -l) -ge $parallel ]]; do sleep 1; done
  run_one "$target" &
  pids+=($!)
  names+=("$target")
done
for i in "${!pids[@]}"; do
  if ! wait "${pids[$i]}"; then failed=1; fi
done

echo
echo "| target | executions | s | exec/s | cov | ft | findings |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for target in "${names[@]}"; do
  line="$(head -n 1 "$out/$target.txt")"
  # fuzz <t>: <n> executions in <s> s (<r> exec/s), cov <c>, ft <f>, findings <k>
  read -r executions seconds rate cov ft findings < <(sed -E \
    's/^fuzz [^:]*: ([^ ]*) executions in ([^ ]*) s \(([^ ]*) exec\/s\), cov ([^,]*), ft ([^,]*), findings (.*)$/\1 \2 \3 \4 \5 \6/' \
    <<<"$line")
  echo "| $target | $executions | $seconds | $rate | $cov | $ft | $findings |"
done
if [[ $failed -ne 0 ]]; then
  echo
  echo "a target has a finding or failed to run:"
  cat "$out"/*.txt
  exit 1
fi
