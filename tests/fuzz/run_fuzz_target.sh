#!/usr/bin/env bash
# Runs one fuzz target from fresh seeds and prints its figures on one line:
#   fuzz <target>: <executions> executions in <s> s (<exec/s> exec/s), cov <cov>, ft <ft>, findings <n>
# Exit 0 when the run ends without a finding, 1 on a finding (the log's end is printed), 77 when the target is not
# built (the ctest is then skipped).
#   run_fuzz_target.sh <fuzzer> <cdik-fuzz-seeds> <work folder> --seconds <s> | --runs <n> [libFuzzer options...]
set -uo pipefail
if [[ $# -lt 5 ]]; then
  echo "usage: $0 <fuzzer> <cdik-fuzz-seeds> <work folder> --seconds <s> | --runs <n> [libFuzzer options...]" >&2
  exit 2
fi
fuzzer="$1" seed_writer="$2" work="$3" mode="$4" amount="$5"
shift 5
if [[ ! -x "$fuzzer" ]]; then
  echo "the fuzz target $fuzzer is not built (configure with -DCDIK_FUZZ=ON; needs clang and libclang-rt-14-dev)"
  exit 77
fi
case "$mode" in
  --seconds) limit="-max_total_time=$amount" ;;
  --runs) limit="-runs=$amount" ;;
  *) echo "$0: give --seconds or --runs" >&2; exit 2 ;;
esac
target="$(basename "$fuzzer")"
target="${target#cdik_fuzz_}"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/findings"
"$seed_writer" "$work/seeds" || exit 1
export LSAN_OPTIONS="suppressions=$(dirname "${BASH_SOURCE[0]}")/lsan_suppressions.txt${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
start=$(date +%s.%N)
# -timeout: an input slower than this is a finding (a hang); -rss_limit_mb: as is a leak or blow-up past 2 GiB.
"$fuzzer" "$limit" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/findings/" "$@" \
  "$work/corpus" "$work/seeds/$target" >"$work/log.txt" 2>&1
status=$?
end=$(date +%s.%N)
executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -n 1)
coverage=$(grep -E '^#[0-9]+.*cov: ' "$work/log.txt" | tail -n 1)
cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$coverage")
ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$coverage")
findings=$(find "$work/findings" -type f | wc -l)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
rate=$(awk -v n="${executions:-0}" -v s="$seconds" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')
echo "fuzz $target: ${executions:-?} executions in $seconds s ($rate exec/s), cov ${cov:-?}, ft ${ft:-?}," \
  "findings $findings"
if [[ $status -ne 0 || $findings -ne 0 || -z "$executions" ]]; then
  echo "--- the end of $work/log.txt (exit $status; findings in $work/findings/):"
  tail -n 60 "$work/log.txt"
  exit 1
fi
