#!/usr/bin/env bash
# The Debian package: `cpack -G DEB` from this build folder into a temporary folder, then
#  - its name is cdik_<version>_amd64.deb and its control fields are set; every Depends entry is a Debian package
#    that apt knows (apt-cache policy has a candidate for it, or a real package provides it);
#  - conffiles lists /etc/cdik/cdik.yaml; it holds the binaries, libraries, CMake package, QoS files, description,
#    example config, the systemd units and the logrotate file;
#  - no ELF file has a RUNPATH other than $ORIGIN-relative ones, and no file names the build or source folder in one;
#  - `dpkg-deb -x` into a fresh root: cdik_node's libraries resolve (ldd) without the build folder, and
#    `cdik_node --check-config --config <root>/etc/cdik/cdik.yaml` succeeds with the source and build folders hidden
#    by an empty tmpfs in a private mount namespace (unshare -m), so the QoS file and the description can only come
#    from the root; the log names the root's QoS file and LD_DEBUG shows cdik's libraries loaded from the root.
#   test_debian_package.sh <build_dir> <source_dir>
set -euo pipefail
trap 'echo "FAIL: line $LINENO: $BASH_COMMAND"' ERR
build_dir="$(cd "$1" && pwd -P)"
source_dir="$(cd "$2" && pwd -P)"
for tool in cpack dpkg-deb dpkg-shlibdeps apt-cache readelf ldd; do
  command -v "$tool" >/dev/null || { echo "SKIP: $tool missing"; exit 77; }
done
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

version="$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build_dir/CPackConfig.cmake")"
[ -n "$version" ] || { echo "FAIL: no CPACK_PACKAGE_VERSION in $build_dir/CPackConfig.cmake"; exit 1; }
start=$SECONDS
(cd "$build_dir" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb="$work/out/cdik_${version}_amd64.deb"
[ -f "$deb" ] || { echo "FAIL: no $deb"; ls "$work/out"; exit 1; }
echo "ok: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB, built in $((SECONDS - start)) s"

field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = cdik ] && [ "$(field Version)" = "$version" ] && [ "$(field Architecture)" = amd64 ]
[ -n "$(field Maintainer)" ] && [ -n "$(field Description)" ]
depends="$(field Depends)"
echo "Depends: $depends"
echo "$depends" | grep -q "libfastrtps" || { echo "FAIL: dpkg-shlibdeps did not fill Depends"; exit 1; }
# Every alternative of every entry, without its version constraint.
missing=0
for package in $(echo "$depends" | tr ',|' '\n\n' | sed -e 's/(.*)//' -e 's/[[:space:]]//g' | sort -u); do
  candidate="$(apt-cache policy "$package" | sed -n 's/^ *Candidate: //p')"
  if [ -n "$candidate" ] && [ "$candidate" != "(none)" ]; then continue; fi
  # A virtual package (libspdlog1.10-fmt9 is libspdlog1.10's): some real package must provide it.
  providers="$(apt-cache showpkg "$package" | sed -n '/^Reverse Provides:/,$p' | sed 1d)"
  if [ -z "$providers" ]; then echo "FAIL: Depends names $package, unknown to apt"; missing=1; fi
done
[ "$missing" = 0 ]
echo "ok: every dependency is a Debian package apt has"

dpkg-deb -e "$deb" "$work/control"
grep -qx /etc/cdik/cdik.yaml "$work/control/conffiles"
[ -x "$work/control/postinst" ]
dpkg-deb -c "$deb" | awk '{print $NF}' >"$work/contents"
for path in ./usr/bin/cdik_node ./usr/bin/cdik-operator ./usr/bin/cdik-listener ./usr/lib/libcdik_core.so \
    ./usr/lib/libcdik_msgs.so ./usr/lib/cmake/cdik/cdikConfig.cmake ./usr/lib/cmake/cdik/cdikTargets.cmake \
    ./usr/share/cdik/qos/cdik_qos.xml ./usr/share/cdik_description/urdf/ur10e.urdf ./etc/cdik/cdik.yaml \
    ./etc/cdik/fastdds-discovery-server.xml ./lib/systemd/system/cdik.service \
    ./lib/systemd/system/cdik-discovery-server.service ./etc/logrotate.d/cdik; do
  grep -qx "$path" "$work/contents" || { echo "FAIL: the package has no $path"; exit 1; }
done
echo "ok: control files and contents"

root="$work/root"
dpkg-deb -x "$deb" "$root"
elf_count=0
while IFS= read -r -d '' file; do
  head -c 4 "$file" | grep -q $'\x7fELF' || continue
  elf_count=$((elf_count + 1))
  runpath="$(readelf -d "$file" | sed -n 's/.*(R\(UN\)\{0,1\}PATH).*\[\(.*\)\]/\2/p')"
  for entry in ${runpath//:/ }; do
    case "$entry" in
      '$ORIGIN'*) ;;
      *) echo "FAIL: $file has RUNPATH entry $entry"; exit 1 ;;
    esac
  done
done < <(find "$root" -type f -print0)
[ "$elf_count" -gt 5 ]
echo "ok: $elf_count ELF files, RUNPATHs only \$ORIGIN-relative"

node="$root/usr/bin/cdik_node"
ldd "$node" >"$work/ldd.txt"
if grep -q "not found" "$work/ldd.txt"; then cat "$work/ldd.txt"; exit 1; fi
if grep -q -e "$build_dir" -e "$source_dir" "$work/ldd.txt"; then echo "FAIL: ldd names the build tree"; cat "$work/ldd.txt"; exit 1; fi
core_library="$(awk '$1 == "libcdik_core.so" {print $3}' "$work/ldd.txt")"
[ "$(realpath "$core_library")" = "$root/usr/lib/libcdik_core.so" ]
echo "ok: ldd resolves cdik_node's libraries, cdik's from the root"

# Domain 176: no other test uses it (tests/deploy/test_service_notify.py has 175). The log goes to stderr.
run_check() {
  env -u CDIK_QOS_FILE -u CDIK_PACKAGE_PATH -u AMENT_PREFIX_PATH LD_DEBUG=libs \
    "$node" --check-config --config "$root/etc/cdik/cdik.yaml" --domain 176
}
hidden=no
if unshare -m true 2>/dev/null; then
  hidden=yes
  export -f run_check
  export node root
  # Hide the source folder (and the build folder, when it is elsewhere) for this one process.
  unshare -m bash -c '
    mount -t tmpfs cdik-hidden "$1" || exit 3
    case "$2" in "$1"/*) ;; *) mount -t tmpfs cdik-hidden "$2" || exit 3 ;; esac
    [ -z "$(ls -A "$1")" ] || exit 3
    run_check' hide "$source_dir" "$build_dir" >"$work/check.log" 2>&1 ||
    { cat "$work/check.log"; echo "FAIL: --check-config from the root"; exit 1; }
else
  run_check >"$work/check.log" 2>&1 || { cat "$work/check.log"; echo "FAIL: --check-config from the root"; exit 1; }
fi
grep -q "configuration ok" "$work/check.log"
grep -q "QoS file $root/usr/share/cdik/qos/cdik_qos.xml" "$work/check.log" ||
  { grep "QoS file" "$work/check.log"; echo "FAIL: the QoS file is not the root's"; exit 1; }
grep -Eq "calling init: $root/usr/(bin/\.\./)?lib/libcdik_core.so" "$work/check.log"
if grep "calling init:" "$work/check.log" | grep -q -e "$build_dir" -e "$source_dir"; then
  echo "FAIL: a library was loaded from the build tree"; exit 1
fi
echo "ok: cdik_node --check-config from the root alone (source and build folders hidden: $hidden)"
