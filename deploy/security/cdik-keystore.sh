#!/usr/bin/env bash
# cdik-keystore.sh — a DDS Security keystore for cdik in SROS2's layout, with openssl alone.
#
#   cdik-keystore.sh create <dir> [--days N] [--protection encrypt|sign|none] [--default-protection P]
#                               [--discovery-protection P] [--rtps-protection P] [--domains MIN-MAX] [--force]
#   cdik-keystore.sh add-enclave <dir> <name> [--days N] [--backdate D] [--template ROLE]
#                               [--signed-by <other keystore>] [--force]
#   cdik-keystore.sh check <dir> [<name>...]
#
# Layout (as `ros2 security create_keystore` / `create_enclave` write it, so either tool can use the other's):
#   public/ca.cert.pem, public/{identity,permissions}_ca.cert.pem -> ca.cert.pem
#   private/ca.key.pem, private/{identity,permissions}_ca.key.pem -> ca.key.pem
#   enclaves/governance.{xml,p7s}
#   enclaves/<name>/{cert.pem,key.pem,permissions.xml,permissions.p7s}
#   enclaves/<name>/{identity_ca.cert.pem,permissions_ca.cert.pem,governance.p7s} -> symlinks to the above
#
# Certificates sign with the identity CA and XML with the permissions CA (one CA, as SROS2 does by default, but a
# keystore made by SROS2 with two distinct CAs works the same). Re-running is idempotent: existing CA, keys and
# certificates are kept unless --force; XML is re-rendered and re-signed only when its content changes.
set -euo pipefail

readonly PROG="${0##*/}"
readonly HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
readonly TEMPLATES="${CDIK_KEYSTORE_TEMPLATES:-$HERE/templates}"
# The enclaves `create` makes, and the permission template (role) each one gets.
readonly DEFAULT_ENCLAVES=(/cdik /operator /supervisor /observer /perception)
readonly CA_SUBJECT="/CN=cdikCA"
readonly CA_DAYS_DEFAULT=3650

die() { echo "$PROG: error: $*" >&2; exit 1; }
note() { echo "$PROG: $*"; }

usage() {
  sed -n '3,8p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

command -v openssl >/dev/null || die "openssl not found in PATH"

# All openssl calls use this minimal config so the host's openssl.cnf (policies, default extensions) does not
# change what we issue.
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
cat >"$TMP/openssl.cnf" <<EOF
[ req ]
distinguished_name = req_dn
[ req_dn ]
[ ca_ext ]
basicConstraints = critical, CA:TRUE, pathlen:1
keyUsage = critical, keyCertSign, cRLSign, digitalSignature
subjectKeyIdentifier = hash
[ ca ]
default_ca = cdik_ca
[ cdik_ca ]
database = $TMP/index.txt
new_certs_dir = $TMP
rand_serial = yes
default_md = sha256
policy = cdik_policy
unique_subject = no
email_in_dn = no
copy_extensions = none
x509_extensions = enclave_ext
[ cdik_policy ]
commonName = supplied
[ enclave_ext ]
basicConstraints = CA:FALSE
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid
EOF
: >"$TMP/index.txt"

# ---- small helpers ---------------------------------------------------------------------------------------------

protection_kind() {  # encrypt|sign|none -> the governance enumeration value
  case "${1,,}" in
    encrypt) echo ENCRYPT ;;
    sign) echo SIGN ;;
    none) echo NONE ;;
    *) die "protection '$1' is not one of encrypt, sign, none" ;;
  esac
}

check_days() { [[ "$1" =~ ^[0-9]+$ && "$1" -ge 1 ]] || die "--days '$1' must be a positive whole number of days"; }

# An enclave name is a ROS 2 namespace-like path (/cdik, /team/arm_1); SROS2 validates it the same way.
normalize_enclave() {
  local name="$1"
  [[ "$name" == /* ]] || name="/$name"
  [[ "$name" =~ ^(/[A-Za-z_][A-Za-z0-9_]*)+$ ]] || die "enclave name '$1' is not a path of [A-Za-z_][A-Za-z0-9_]* tokens"
  echo "$name"
}

new_key() {  # ECDSA P-256 (DDS Security 9.3.1 and SROS2: prime256v1), unencrypted PKCS#8 PEM, owner-only
  (umask 077 && openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 \
      -pkeyopt ec_param_enc:named_curve -out "$1" 2>"$TMP/err") || die "$1: key generation failed: $(cat "$TMP/err")"
}

# openssl ca takes absolute start/end dates (YYYYMMDDHHMMSSZ); `x509 -req -days` cannot start in the past, and
# this openssl (3.0) has no `x509 -not_before`, so a backdated (e.g. already expired) certificate goes through here.
utc_stamp() { date -u -d "$1" +%Y%m%d%H%M%SZ; }

# Fast DDS reads the permissions' validity as xs:dateTime, UTC: 2026-12-18T16:40:00
cert_date_iso() { date -u -d "$(openssl x509 -in "$1" -noout "-$2" | cut -d= -f2-)" +%Y-%m-%dT%H:%M:%S; }

link_rel() {  # link_rel <target> <link>: a relative symlink, as SROS2 makes, so the keystore can be moved
  local target="$1" link="$2" rel
  rel="$(realpath -s --relative-to="$(dirname "$link")" "$target")"
  if [[ -L "$link" && "$(readlink "$link")" == "$rel" ]]; then return 0; fi
  ln -sfn "$rel" "$link"
}

# The signed document is S/MIME multipart/signed with the XML as a text/plain part and a detached PKCS#7 signature
# (SHA-256): SROS2 signs with PKCS7_sign(DETACHED|TEXT) written by SMIME_write_PKCS7, which is exactly
# `openssl smime -sign -text` (detached is smime's default, S/MIME its default output format); Fast DDS reads it with
# SMIME_read_PKCS7 + PKCS7_verify(PKCS7_TEXT). Not -outform PEM: that drops the detached content.
sign_xml() {  # sign_xml <xml> <p7s> <keystore>
  local xml="$1" p7s="$2" ks="$3"
  if [[ -f "$p7s" ]] && verify_p7s "$p7s" "$ks/public/permissions_ca.cert.pem" "$TMP/signed.xml" 2>/dev/null \
      && cmp -s <(tr -d '\r' <"$TMP/signed.xml") "$xml"; then
    return 0  # already signed by this CA over this very content
  fi
  openssl smime -sign -text -md sha256 -in "$xml" -out "$p7s.tmp" \
      -signer "$ks/public/permissions_ca.cert.pem" -inkey "$ks/private/permissions_ca.key.pem" 2>"$TMP/err" \
    || die "$xml: signing failed: $(cat "$TMP/err")"
  mv -f "$p7s.tmp" "$p7s"
  note "signed $p7s"
}

verify_p7s() {  # verify_p7s <p7s> <ca cert> <out: the signed content>
  openssl smime -verify -text -in "$1" -CAfile "$2" -purpose any -out "$3" 2>"$TMP/verr"
}

write_if_changed() {  # write_if_changed <file>  (content on stdin); true if the file changed
  cat >"$TMP/new"
  if [[ -f "$1" ]] && cmp -s "$TMP/new" "$1"; then return 1; fi
  mv -f "$TMP/new" "$1"
  return 0
}

render() {  # render <template> KEY=VALUE... : replaces each @KEY@; fails on a placeholder left over
  local tpl="$1"; shift
  [[ -f "$tpl" ]] || die "$tpl: template not found"
  local content kv
  content="$(<"$tpl")"
  for kv in "$@"; do content="${content//@${kv%%=*}@/${kv#*=}}"; done
  if grep -qE '@[A-Z_]+@' <<<"$content"; then
    die "$tpl: placeholder(s) not filled: $(grep -oE '@[A-Z_]+@' <<<"$content" | sort -u | tr '\n' ' ')"
  fi
  printf '%s\n' "$content"
}

# Settings of a keystore are kept next to it so that `create` again without options (or `add-enclave`) keeps them.
conf_get() {  # conf_get <keystore> <key> <default>
  local f="$1/cdik-keystore.conf" v=""
  [[ -f "$f" ]] && v="$(sed -n "s/^$2=//p" "$f" | tail -n1)"
  echo "${v:-$3}"
}

# ---- the CA and the governance ---------------------------------------------------------------------------------

ensure_ca() {  # ensure_ca <keystore> <days> <force>
  local ks="$1" days="$2" force="$3"
  mkdir -p "$ks/public" "$ks/enclaves"
  (umask 077 && mkdir -p "$ks/private")
  local cert="$ks/public/identity_ca.cert.pem" key="$ks/private/identity_ca.key.pem"
  if [[ "$force" == 0 && -e "$cert" ]]; then
    [[ -f "$key" ]] || die "$key: missing while $cert exists (cannot sign without the CA key; --force makes a new CA)"
    [[ -f "$ks/public/permissions_ca.cert.pem" && -f "$ks/private/permissions_ca.key.pem" ]] \
      || die "$ks/public/permissions_ca.cert.pem or its key is missing (--force makes a new CA)"
    return 0
  fi
  rm -f "$ks"/public/{ca,identity_ca,permissions_ca}.cert.pem "$ks"/private/{ca,identity_ca,permissions_ca}.key.pem
  new_key "$ks/private/ca.key.pem"
  openssl req -x509 -new -config "$TMP/openssl.cnf" -extensions ca_ext -key "$ks/private/ca.key.pem" \
      -subj "$CA_SUBJECT" -days "$days" -sha256 -out "$ks/public/ca.cert.pem" 2>"$TMP/err" \
    || die "$ks/public/ca.cert.pem: CA creation failed: $(cat "$TMP/err")"
  local f
  for f in identity_ca permissions_ca; do
    link_rel "$ks/public/ca.cert.pem" "$ks/public/$f.cert.pem"
    link_rel "$ks/private/ca.key.pem" "$ks/private/$f.key.pem"
  done
  note "created CA $ks/public/ca.cert.pem (${CA_SUBJECT#/}, $days days)"
}

ensure_governance() {  # ensure_governance <keystore>
  local ks="$1" dmin dmax
  dmin="$(conf_get "$ks" domains 0-230)"; dmax="${dmin#*-}"; dmin="${dmin%-*}"
  # Each value into a variable first: a failure inside $(...) in an argument list would not stop the script.
  local disc rtps sens dflt
  disc="$(protection_kind "$(conf_get "$ks" discovery_protection encrypt)")"
  rtps="$(protection_kind "$(conf_get "$ks" rtps_protection none)")"
  sens="$(protection_kind "$(conf_get "$ks" protection encrypt)")"
  dflt="$(protection_kind "$(conf_get "$ks" default_protection sign)")"
  render "$TEMPLATES/governance.xml.in" DOMAIN_MIN="$dmin" DOMAIN_MAX="$dmax" DISCOVERY_PROTECTION="$disc" \
      RTPS_PROTECTION="$rtps" SENSITIVE_PROTECTION="$sens" DEFAULT_PROTECTION="$dflt" >"$TMP/rendered"
  if write_if_changed "$ks/enclaves/governance.xml" <"$TMP/rendered"; then note "wrote $ks/enclaves/governance.xml"; fi
  sign_xml "$ks/enclaves/governance.xml" "$ks/enclaves/governance.p7s" "$ks"
}

# ---- enclaves --------------------------------------------------------------------------------------------------

role_of() {  # the permission template of an enclave: its last path token when a template has that name
  local base="${1##*/}"
  if [[ -f "$TEMPLATES/permissions/$base.xml.in" ]]; then echo "$base"; else echo observer; fi
}

# ensure_enclave <keystore> <name> <days> <backdate days> <role or ""> <signing keystore> <force>
ensure_enclave() {
  local ks="$1" name="$2" days="$3" backdate="$4" role="$5" signer_ks="$6" force="$7"
  local dir="$ks/enclaves${name}"
  mkdir -p "$dir"
  link_rel "$ks/public/identity_ca.cert.pem" "$dir/identity_ca.cert.pem"
  link_rel "$ks/public/permissions_ca.cert.pem" "$dir/permissions_ca.cert.pem"
  link_rel "$ks/enclaves/governance.p7s" "$dir/governance.p7s"

  # A CA made anew (--force) invalidates every certificate it did not sign: re-issue those too.
  local stale=0
  if [[ -f "$dir/cert.pem" && "$signer_ks" == "$ks" ]] \
      && ! openssl verify -CAfile "$ks/public/identity_ca.cert.pem" -no_check_time "$dir/cert.pem" >/dev/null 2>&1; then
    stale=1
  fi
  if [[ "$force" == 1 || "$stale" == 1 || ! -f "$dir/cert.pem" || ! -f "$dir/key.pem" ]]; then
    local start end
    start="$(utc_stamp "now - $backdate days")"
    end="$(utc_stamp "now - $backdate days + $days days")"
    new_key "$dir/key.pem"
    # The subject is CN=<enclave>, as SROS2's; a '/' inside an -subj value is escaped.
    openssl req -new -config "$TMP/openssl.cnf" -key "$dir/key.pem" -subj "/CN=${name//\//\\/}" \
        -out "$TMP/enclave.csr" 2>"$TMP/err" || die "$dir: certificate request failed: $(cat "$TMP/err")"
    openssl ca -batch -config "$TMP/openssl.cnf" -notext -in "$TMP/enclave.csr" -out "$dir/cert.pem" \
        -cert "$signer_ks/public/identity_ca.cert.pem" -keyfile "$signer_ks/private/identity_ca.key.pem" \
        -startdate "$start" -enddate "$end" 2>"$TMP/err" \
      || die "$dir/cert.pem: signing failed: $(cat "$TMP/err")"
    : >"$TMP/index.txt"
    note "issued $dir/cert.pem (CN=$name, $start .. $end$([[ "$signer_ks" != "$ks" ]] && echo ", signed by $signer_ks's CA"))"
  fi

  # The grant is valid exactly as long as the certificate, so re-rendering is stable across runs.
  [[ -n "$role" ]] || role="$(role_of "$name")"
  local dmin dmax
  dmin="$(conf_get "$ks" domains 0-230)"; dmax="${dmin#*-}"; dmin="${dmin%-*}"
  local not_before not_after
  not_before="$(cert_date_iso "$dir/cert.pem" startdate)"
  not_after="$(cert_date_iso "$dir/cert.pem" enddate)"
  render "$TEMPLATES/permissions/$role.xml.in" ENCLAVE="$name" DOMAIN_MIN="$dmin" DOMAIN_MAX="$dmax" \
      NOT_BEFORE="$not_before" NOT_AFTER="$not_after" >"$TMP/rendered"
  if write_if_changed "$dir/permissions.xml" <"$TMP/rendered"; then note "wrote $dir/permissions.xml (role $role)"; fi
  sign_xml "$dir/permissions.xml" "$dir/permissions.p7s" "$ks"
}

# ---- subcommands -----------------------------------------------------------------------------------------------

cmd_create() {
  local ks="" days="" force=0 conf=()
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --days) check_days "${2:-}"; days="$2"; shift 2 ;;
      --protection|--default-protection|--discovery-protection|--rtps-protection)
        protection_kind "${2:-}" >/dev/null; local k="${1#--}"; conf+=("${k//-/_}=${2,,}"); shift 2 ;;
      --domains)
        [[ "${2:-}" =~ ^[0-9]+-[0-9]+$ ]] || die "--domains '${2:-}' must be MIN-MAX, e.g. 0-230"
        conf+=("domains=$2"); shift 2 ;;
      --force) force=1; shift ;;
      -h|--help) usage ;;
      -*) die "create: unknown option '$1'" ;;
      *) [[ -z "$ks" ]] || die "create: one keystore directory only (got '$ks' and '$1')"; ks="$1"; shift ;;
    esac
  done
  [[ -n "$ks" ]] || usage
  mkdir -p "$ks"
  ks="$(cd "$ks" && pwd)"
  # Options given now replace the stored ones; others keep what the keystore had.
  local kv
  for kv in "${conf[@]}"; do
    touch "$ks/cdik-keystore.conf"
    sed -i "/^${kv%%=*}=/d" "$ks/cdik-keystore.conf"
    echo "$kv" >>"$ks/cdik-keystore.conf"
  done
  ensure_ca "$ks" "${days:-$CA_DAYS_DEFAULT}" "$force"
  ensure_governance "$ks"
  local name
  for name in "${DEFAULT_ENCLAVES[@]}"; do
    ensure_enclave "$ks" "$name" "${days:-$CA_DAYS_DEFAULT}" 0 "" "$ks" "$force"
  done
  # Enclaves added with add-enclave keep their own role and dates, so create does not redo them; say which ones
  # no longer chain to the (new) CA.
  local k
  while IFS= read -r k; do
    name="/${k%/cert.pem}"
    [[ " ${DEFAULT_ENCLAVES[*]} " == *" $name "* ]] && continue
    openssl verify -CAfile "$ks/public/identity_ca.cert.pem" -no_check_time "$ks/enclaves$name/cert.pem" \
        >/dev/null 2>&1 || note "note: $ks/enclaves$name/cert.pem is not signed by this CA (re-run add-enclave)"
  done < <(cd "$ks/enclaves" && find . -name cert.pem -printf '%P\n' | sort)
  note "keystore ready: $ks"
}

cmd_add_enclave() {
  local ks="" name="" days="$CA_DAYS_DEFAULT" backdate=0 role="" signer="" force=0
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --days) check_days "${2:-}"; days="$2"; shift 2 ;;
      --backdate) [[ "${2:-}" =~ ^[0-9]+$ ]] || die "--backdate '${2:-}' must be a whole number of days"
        backdate="$2"; shift 2 ;;
      --template) [[ -f "$TEMPLATES/permissions/${2:-}.xml.in" ]] \
          || die "--template '${2:-}': no $TEMPLATES/permissions/${2:-}.xml.in"; role="$2"; shift 2 ;;
      --signed-by) signer="${2:-}"; shift 2 ;;
      --force) force=1; shift ;;
      -h|--help) usage ;;
      -*) die "add-enclave: unknown option '$1'" ;;
      *) if [[ -z "$ks" ]]; then ks="$1"; elif [[ -z "$name" ]]; then name="$1"
         else die "add-enclave: unexpected argument '$1'"; fi; shift ;;
    esac
  done
  [[ -n "$ks" && -n "$name" ]] || usage
  [[ -f "$ks/enclaves/governance.p7s" && -e "$ks/private/identity_ca.key.pem" ]] \
    || die "$ks: not a keystore (no enclaves/governance.p7s or private/identity_ca.key.pem); run '$PROG create $ks' first"
  ks="$(cd "$ks" && pwd)"
  name="$(normalize_enclave "$name")"
  if [[ -n "$signer" ]]; then
    # An identity from another CA (e.g. to test that a wrong-CA certificate is refused); the permissions are
    # still signed by this keystore's permissions CA, so only the identity is wrong.
    [[ -f "$signer/public/identity_ca.cert.pem" && -e "$signer/private/identity_ca.key.pem" ]] \
      || die "--signed-by $signer: no public/identity_ca.cert.pem + private/identity_ca.key.pem there"
    signer="$(cd "$signer" && pwd)"
    force=1  # a certificate from the other CA replaces whatever this enclave had
  else
    signer="$ks"
  fi
  ensure_enclave "$ks" "$name" "$days" "$backdate" "$role" "$signer" "$force"
}

cmd_check() {
  local ks="${1:-}"; [[ -n "$ks" ]] || usage; shift
  [[ -d "$ks" ]] || die "$ks: no such directory"
  local fails=0 name
  bad() { echo "$PROG: FAIL: $*" >&2; fails=$((fails + 1)); }
  local ca_id="$ks/public/identity_ca.cert.pem" ca_perm="$ks/public/permissions_ca.cert.pem"
  for f in "$ca_id" "$ca_perm" "$ks/enclaves/governance.p7s"; do [[ -f "$f" ]] || bad "$f: missing"; done
  [[ "$fails" == 0 ]] || die "$ks: not a keystore ($fails missing files)"

  # XML schemas: Fast DDS 2.9.1's, from the shared data when present (xmllint optional).
  local xsd_dir="${CDIK_XSD_DIR:-${CDIK_SHARED_DIR:-$HERE/../../../shared}/data/fastdds-2.9.1-xsd}"
  local have_xsd=0
  [[ -f "$xsd_dir/governance.xsd" ]] && command -v xmllint >/dev/null && have_xsd=1
  [[ "$have_xsd" == 1 ]] || note "no XSD check ($xsd_dir/governance.xsd or xmllint missing)"

  if ! verify_p7s "$ks/enclaves/governance.p7s" "$ca_perm" "$TMP/gov.xml"; then
    bad "$ks/enclaves/governance.p7s: signature does not verify against $ca_perm: $(tail -n1 "$TMP/verr")"
  elif [[ "$have_xsd" == 1 ]] && ! xmllint --noout --schema "$xsd_dir/governance.xsd" "$TMP/gov.xml" 2>"$TMP/xerr"; then
    bad "$ks/enclaves/governance.p7s: signed XML is not valid governance: $(head -n3 "$TMP/xerr")"
  fi

  local names=("$@")
  if [[ ${#names[@]} -eq 0 ]]; then
    while IFS= read -r k; do names+=("/${k%/key.pem}"); done \
      < <(cd "$ks/enclaves" && find . -name key.pem -printf '%P\n' | sort)
  fi
  for name in "${names[@]}"; do
    name="$(normalize_enclave "$name")"
    local dir="$ks/enclaves$name" f ok=1
    for f in cert.pem key.pem identity_ca.cert.pem permissions_ca.cert.pem governance.p7s permissions.p7s; do
      [[ -f "$dir/$f" ]] || { bad "$dir/$f: missing"; ok=0; }
    done
    [[ "$ok" == 1 ]] || continue
    openssl verify -CAfile "$dir/identity_ca.cert.pem" "$dir/cert.pem" >"$TMP/verr" 2>&1 \
      || bad "$dir/cert.pem: does not verify against its identity CA: $(grep -m1 -i error "$TMP/verr" || tail -n1 "$TMP/verr")"
    local subj
    subj="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
    [[ "$subj" == "CN=$name" ]] || bad "$dir/cert.pem: subject is '$subj', expected 'CN=$name'"
    cmp -s <(openssl x509 -in "$dir/cert.pem" -noout -pubkey) <(openssl pkey -in "$dir/key.pem" -pubout 2>/dev/null) \
      || bad "$dir/key.pem: does not match cert.pem"
    if ! verify_p7s "$dir/permissions.p7s" "$dir/permissions_ca.cert.pem" "$TMP/perm.xml"; then
      bad "$dir/permissions.p7s: signature does not verify: $(tail -n1 "$TMP/verr")"
    else
      if [[ "$have_xsd" == 1 ]] && ! xmllint --noout --schema "$xsd_dir/permissions.xsd" "$TMP/perm.xml" 2>"$TMP/xerr"; then
        bad "$dir/permissions.p7s: signed XML is not valid permissions: $(head -n3 "$TMP/xerr")"
      fi
      grep -q "<subject_name>CN=$name</subject_name>" "$TMP/perm.xml" \
        || bad "$dir/permissions.p7s: no grant for subject CN=$name"
    fi
  done
  [[ "$fails" == 0 ]] || die "$ks: $fails problem(s)"
  note "$ks: OK (${#names[@]} enclaves)"
}

case "${1:-}" in
  create) shift; cmd_create "$@" ;;
  add-enclave) shift; cmd_add_enclave "$@" ;;
  check) shift; cmd_check "$@" ;;
  -h|--help|"") usage ;;
  *) die "unknown subcommand '$1' (create, add-enclave, check)" ;;
esac
