#!/usr/bin/env bash
# Validates every Fast DDS XML file of qos/ against Fast DDS 2.9.1's fastRTPS_profiles.xsd (kept in
# ../shared: Debian ships no XSD). Skips (77) when ../shared or xmllint is absent.
#   check_qos_xsd.sh <shared dir> <qos dir>
set -euo pipefail
shared_dir="$1"
qos_dir="$2"
xsd="$shared_dir/data/fastdds-2.9.1-xsd/fastRTPS_profiles.xsd"
if [[ ! -f "$xsd" ]]; then
  echo "SKIP: $xsd not found (../shared is absent)"
  exit 77
fi
if ! command -v xmllint >/dev/null; then
  echo "SKIP: xmllint not installed (libxml2-utils)"
  exit 77
fi
shopt -s nullglob
files=("$qos_dir"/*.xml)
if [[ ${#files[@]} -eq 0 ]]; then
  echo "FAIL: no XML files in $qos_dir"
  exit 1
fi
xmllint --noout --schema "$xsd" "${files[@]}"
