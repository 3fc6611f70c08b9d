#!/usr/bin/env bash
# systemd-analyze verify on deploy/systemd/*.service: no diagnostic at all (verify exits 0 even on unknown keys or
# unparsable values, so its output must be empty), and the key settings of cdik.service present. cdik.service's
# ExecStart is pointed at the built cdik_node (verify checks that the binary exists); a deliberately broken copy
# must be reported, so the check is not blind. Works without systemd as PID 1 (a container).
#   test_systemd_units.sh <source_dir> <cdik_node>
set -euo pipefail
source_dir="$1"
node_exe="$2"
command -v systemd-analyze >/dev/null || { echo "SKIP: systemd-analyze missing (Debian package systemd)"; exit 77; }
command -v fast-discovery-server >/dev/null || { echo "SKIP: fast-discovery-server missing (fastdds-tools)"; exit 77; }
units="$source_dir/deploy/systemd"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

verify_quietly() {  # prints verify's diagnostics; fails when there are any
  local output
  output="$(systemd-analyze verify "$@" 2>&1)" || { echo "$output"; return 1; }
  [ -z "$output" ] || { echo "$output"; return 1; }
}

sed "s|^ExecStart=/usr/bin/cdik_node |ExecStart=$node_exe |" "$units/cdik.service" >"$work/cdik.service"
grep -q "^ExecStart=$node_exe --config /etc/cdik/cdik.yaml$" "$work/cdik.service"
cp "$units/cdik-discovery-server.service" "$work/"
verify_quietly "$work/cdik.service" "$work/cdik-discovery-server.service"
echo "ok: both units verify without a diagnostic"

# What the deployment promises, each a line of cdik.service.
for setting in Type=notify WatchdogSec= Restart=on-failure RestartPreventExitStatus=2 User=cdik LimitRTPRIO= \
    LimitMEMLOCK=infinity CPUAffinity= LogsDirectory=cdik "ExecStart=/usr/bin/cdik_node --config /etc/cdik/"; do
  grep -q "^$setting" "$units/cdik.service" || { echo "FAIL: cdik.service has no $setting"; exit 1; }
done
grep -q "^ExecStart=/usr/bin/fast-discovery-server -x cdik_discovery_server@/etc/cdik/fastdds-discovery-server.xml$" \
  "$units/cdik-discovery-server.service"
grep -q 'profile_name="cdik_discovery_server"' "$source_dir/deploy/fastdds-discovery-server.xml"
echo "ok: the settings are there"

# The negative control: a misspelt key and a bad duration.
sed -e 's/^LimitRTPRIO=/LimitRTPRO=/' -e 's/^WatchdogSec=.*/WatchdogSec=two/' "$work/cdik.service" >"$work/broken.service"
if verify_quietly "$work/broken.service" >"$work/broken.log"; then
  echo "FAIL: verify reported nothing on a broken unit"; exit 1
fi
grep -q "LimitRTPRO" "$work/broken.log" && grep -q "two" "$work/broken.log"
echo "ok: a broken copy is reported"
