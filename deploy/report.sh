#!/usr/bin/env bash
# The report: the paper's Table I and Fig. 2 regenerated from this build's own runs, cdik beside plain CLIK and a
# velocity damper (in cdik's metric and in the joint metric) on the same paths
# (components/tools/include/cdik/tools/baselines.hpp), every distance measured by cdik_reference. Tables
# (markdown, CSV), PNGs and report.md go to the output folder.
#   deploy/report.sh [--out DIR] [--update-docs] [build_dir]
# build_dir: default build/ (configured and built by deploy/build.sh when it is not configured yet; the tools the
# report runs are brought up to date every time). DIR: default <build_dir>/report. --update-docs: also copy the
# PNGs to docs/figures/, the ones README.md embeds (off by default, so that a run leaves the git tree alone).
# About 2 minutes on the project's 2-core machine (README "Report").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$root/build"
out_dir=""
update_docs=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out_dir="$2"; shift 2 ;;
    --update-docs) update_docs=1; shift ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}"; exit 0 ;;
    -*) echo "report.sh: unknown option $1" >&2; exit 2 ;;
    *) build_dir="$1"; shift ;;
  esac
done
out_dir="${out_dir:-$build_dir/report}"
start=$SECONDS
"$root/deploy/install-deps.sh"
[ -f "$build_dir/CMakeCache.txt" ] || "$root/deploy/build.sh" "$build_dir"
cmake --build "$build_dir" --target cdik_description cdik-table1 cdik-track cdik-bimanual-path
tools="$build_dir/components/tools"
mkdir -p "$out_dir/logs"
rm -f "$out_dir/table1_summary.csv"

# One line per run, with its time and the time since the start.
run() {
  local name="$1"
  shift
  local run_start=$SECONDS
  local log="$out_dir/logs/${name// /_}.log"
  printf '  %-40s ' "$name"
  if ! "$@" >"$log" 2>&1; then
    echo "FAILED (log: $log)"
    tail -20 "$log" >&2
    exit 1
  fi
  echo "$((SECONDS - run_start)) s (total $((SECONDS - start)) s)"
}

methods=(cdik clik velocity-damper velocity-damper-joint)
echo "=== Table I on ur10e_box: the circumnavigation at 5, 10, 15 mm, each method (5-10 s a run)"
for method in "${methods[@]}"; do
  for clearance in 5 10 15; do
    run "table1 $method ${clearance}mm" "$tools/cdik-table1" --clearances "$clearance" --methods "$method" \
      --out-dir "$out_dir" --summary-csv "$out_dir/table1_summary.csv"
  done
done
echo "=== bimanual_ur5: both hands reach for the central box, then hand over (15-30 s a run)"
run "bimanual path" "$tools/cdik-bimanual-path" --out "$out_dir/bimanual_path.csv"
for method in "${methods[@]}"; do
  run "bimanual $method" "$tools/cdik-track" --scene bimanual_ur5 --trajectory "$out_dir/bimanual_path.csv" \
    --method "$method" --out "$out_dir/bimanual_$method.csv"
done
echo "=== tables and figures"
run "figures" "${CDIK_VENV:-$root/.venv}/bin/python" "$root/deploy/report_figures.py" "$out_dir"
cat "$out_dir/table1.md" "$out_dir/bimanual.md"
if [[ $update_docs -eq 1 ]]; then
  mkdir -p "$root/docs/figures"
  cp "$out_dir"/*.png "$root/docs/figures/"
  echo "copied the PNGs to docs/figures/"
fi
echo "report: $out_dir/report.md (tables, figures; logs in $out_dir/logs), $((SECONDS - start)) s"
