#!/usr/bin/env bash
# The main job: installs what is missing, builds, then runs cdik on the embedded default scene (ur10e_box):
# the paper's obstacle circumnavigation tracked offline by the real-time step() (Table I figures).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/install-deps.sh"
build_dir="${CDIK_BUILD_DIR:-$root/build}"
"$root/deploy/build.sh" "$build_dir"
out_dir="${CDIK_OUT_DIR:-$build_dir/demo}"
mkdir -p "$out_dir"
echo "=== Table I on ur10e_box (reference, tracked CSVs in $out_dir)"
"$build_dir/components/tools/cdik-table1" --clearances 5,10,15 --out-dir "$out_dir"
