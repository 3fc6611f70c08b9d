#!/usr/bin/env bash
# Usage: run_find_package_test.sh <cdik build dir> <cdik source dir>
#
# Installs the (already built) cdik build into a scratch prefix, then configures, builds and runs the
# consumer project next to this script against that prefix only. Fails unless the consumer prints
# the ROS 2 DDS name of PoseStamped and the installed package files do not point back into the build.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 <build_dir> <source_dir>" >&2
  exit 2
fi
build_dir=$(cd "$1" && pwd)
source_dir=$(cd "$2" && pwd)

scratch=$(mktemp -d "${TMPDIR:-/tmp}/cdik-find-package.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
prefix="$scratch/prefix"
consumer_build="$scratch/consumer-build"

echo "== installing $build_dir into $prefix"
cmake --install "$build_dir" --prefix "$prefix" > "$scratch/install.log" || {
  cat "$scratch/install.log"
  exit 1
}

# An installed package that still names the build tree works only on this machine, only until the
# build folder goes away: reject it.
if grep -rl --fixed-strings "$build_dir" "$prefix"/lib*/cmake/cdik; then
  echo "FAIL: installed CMake package files refer to the build tree $build_dir" >&2
  exit 1
fi

generator_args=()
if command -v ninja > /dev/null; then
  generator_args=(-G Ninja)
fi

echo "== configuring the consumer against $prefix"
cmake -S "$source_dir/tests/package" -B "$consumer_build" "${generator_args[@]}" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release
echo "== building the consumer"
cmake --build "$consumer_build"

echo "== running the consumer"
output=$("$consumer_build/print_pose_stamped_type_name")
expected="geometry_msgs::msg::dds_::PoseStamped_"
if [[ "$output" != "$expected" ]]; then
  echo "FAIL: consumer printed '$output', expected '$expected'" >&2
  exit 1
fi
echo "PASS: consumer printed $output"
