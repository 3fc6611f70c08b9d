#!/usr/bin/env bash
# Builds the Debian package from a build folder (cpack -G DEB) and installs it the way a robot computer would, with
# `apt install ./cdik_<version>_amd64.deb`, into a fresh Debian 12 root made by debootstrap (minbase, from
# deb.debian.org), then runs `cdik_node --check-config --config /etc/cdik/cdik.yaml` in that root. Prints the
# figures (package size, apt's download and install, time). Long (downloads): not part of the tests. As root.
#   deploy/package.sh [build_dir]           (CDIK_CHROOT_CACHE: where the pristine root is kept, default /var/tmp)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(cd "${1:-$root/build}" && pwd)"
cache="${CDIK_CHROOT_CACHE:-/var/tmp}/cdik-bookworm-minbase"
mirror="${CDIK_DEBIAN_MIRROR:-http://deb.debian.org/debian}"
[ "$(id -u)" -eq 0 ] || { echo "package.sh: run as root (debootstrap, chroot)" >&2; exit 1; }
command -v debootstrap >/dev/null || { apt-get install -y -q --no-install-recommends debootstrap; }

work="$(mktemp -d /var/tmp/cdik-package.XXXXXX)"
target="$work/root"
cleanup() {
  for mount in "$target/dev/pts" "$target/dev" "$target/proc" "$target/sys"; do
    mountpoint -q "$mount" 2>/dev/null && umount -l "$mount"
  done
  rm -rf "$work"
}
trap cleanup EXIT

start=$SECONDS
(cd "$build_dir" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb="$(ls "$work"/out/cdik_*_amd64.deb)"
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB, installed size $(dpkg-deb -f "$deb" Installed-Size) KiB, built in $((SECONDS - start)) s"
echo "Depends: $(dpkg-deb -f "$deb" Depends)"
echo "Recommends: $(dpkg-deb -f "$deb" Recommends)"

# A pristine minbase root, made once; every run installs into a fresh copy of it.
if [ ! -x "$cache/usr/bin/apt-get" ]; then
  start=$SECONDS
  rm -rf "$cache.partial"
  debootstrap --variant=minbase bookworm "$cache.partial" "$mirror" >"$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log"; exit 1; }
  mv "$cache.partial" "$cache"
  echo "debootstrap (minbase bookworm): $((SECONDS - start)) s"
fi
cp -a "$cache" "$target"
echo "fresh root: $(du -sxm "$target" | cut -f1) MiB"
mount --bind /dev "$target/dev"
mount --bind /dev/pts "$target/dev/pts"
mount -t proc proc "$target/proc"
mount -t sysfs sysfs "$target/sys"
cp /etc/resolv.conf "$target/etc/resolv.conf"
cp "$deb" "$target/tmp/"

start=$SECONDS
chroot "$target" /usr/bin/env DEBIAN_FRONTEND=noninteractive apt-get update -q >"$work/apt.log" 2>&1 ||
  { cat "$work/apt.log"; exit 1; }
chroot "$target" /usr/bin/env DEBIAN_FRONTEND=noninteractive apt-get install -y "/tmp/$(basename "$deb")" \
  >>"$work/apt.log" 2>&1 || { tail -40 "$work/apt.log"; exit 1; }
echo "apt install ./$(basename "$deb"): $((SECONDS - start)) s (with apt-get update)"
grep -E "newly installed|^Need to get|^After this operation" "$work/apt.log" | sed 's/^/  apt: /'
echo "root after install: $(du -sxm "$target" | cut -f1) MiB"

chroot "$target" getent passwd cdik >/dev/null || { echo "FAIL: postinst made no cdik user"; exit 1; }
chroot "$target" /usr/bin/cdik_node --check-config --config /etc/cdik/cdik.yaml --domain 176 >"$work/check.log" 2>&1 ||
  { cat "$work/check.log"; echo "FAIL: --check-config in the root"; exit 1; }
grep -o "QoS file [^)]*" "$work/check.log" | head -1 | sed 's/^/check-config: /'
grep -q "configuration ok" "$work/check.log"
echo "check-config: configuration ok (in the fresh Debian 12 root, as installed by apt)"
