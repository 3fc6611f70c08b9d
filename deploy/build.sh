#!/usr/bin/env bash
# Configures and builds cdik into a build folder (default: build/). Extra arguments go to CMake's configure.
#   deploy/build.sh [build_dir] [-DOPTION=VALUE ...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$root/build}"
shift || true
jobs="${CDIK_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="${CDIK_BUILD_TYPE:-Release}" \
  -DCDIK_VENV="${CDIK_VENV:-$root/.venv}" "$@" >"$build_dir.configure.log" 2>&1 || {
  cat "$build_dir.configure.log"; exit 1; }
cmake --build "$build_dir" -j "$jobs"
