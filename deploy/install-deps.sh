#!/usr/bin/env bash
# Installs everything cdik needs on Debian 12: the Debian packages (one list, below) and the
# Python virtual environment for the test peers (pinned in deploy/requirements.txt).
# Idempotent: when everything is present it only checks, and touches nothing.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
venv="${CDIK_VENV:-$root/.venv}"

# The one list of Debian packages. Keep it sorted.
debian_packages=(
  build-essential
  chromium
  clang
  clang-format
  clang-tidy
  cmake
  default-jre-headless
  fastdds-tools
  fastddsgen
  git
  iproute2
  libassimp-dev
  libbenchmark-dev
  libccd-dev
  libclang-rt-14-dev
  libcli11-dev
  libeigen3-dev
  libfastcdr-dev
  libfastrtps-dev
  libfcl-dev
  libgtest-dev
  liboctomap-dev
  libqhull-dev
  libspdlog-dev
  libssl-dev
  libsystemd-dev
  libtinyxml2-dev
  liburdfdom-dev
  libxml2-utils
  libyaml-cpp-dev
  ninja-build
  octomap-tools
  openssl
  pkg-config
  python3-venv
  systemd
)

# Test equipment, not the product: the real ROS 2 builds in ../shared/ros2-*/ (tests/ros2) run on Debian's
# libraries, listed by each build's debian-packages.txt; building the cdik_msgs ROS 2 package on them (rosidl's
# Python bindings) also needs Python's headers and setuptools. Only where ../shared is there.
shared="${CDIK_SHARED_DIR:-$root/../shared}"
ros2_lists=("$shared"/ros2-*/debian-packages.txt)
if [ -e "${ros2_lists[0]}" ]; then
  debian_packages+=(python3-dev python3-setuptools)
  while read -r pkg; do
    [ -n "$pkg" ] && debian_packages+=("$pkg")
  done < <(grep -hv '^#' "${ros2_lists[@]}" | tr -s ' \t' '\n' | sort -u)
fi

missing=()
for pkg in "${debian_packages[@]}"; do
  # dpkg-query is fast and reads only the local database.
  status="$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)"
  [ "$status" = "installed" ] || missing+=("$pkg")
done

if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: must run as root to install packages (or install them yourself)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#debian_packages[@]} Debian packages present"
fi

# The Python venv for test peers and plotting, made from the machine's CPython 3.11 (pyenv here).
python_bin="${CDIK_PYTHON:-}"
if [ -z "$python_bin" ]; then
  for candidate in "$HOME/.pyenv/versions/3.11.7/bin/python3" python3.11 python3; do
    if command -v "$candidate" >/dev/null 2>&1; then python_bin="$(command -v "$candidate")"; break; fi
  done
fi
requirements="$here/requirements.txt"
stamp="$venv/.cdik-requirements"
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && cmp -s "$requirements" "$stamp"; then
  echo "install-deps: Python venv $venv up to date"
else
  echo "install-deps: building Python venv $venv from $python_bin"
  "$python_bin" -m venv "$venv"
  "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$requirements"
  cp "$requirements" "$stamp"
fi
