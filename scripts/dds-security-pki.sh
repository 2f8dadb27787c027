#!/usr/bin/env bash
# Makes a test PKI for DDS Security (Cyclone's authentication, access-control and crypto plugins):
#   identity CA and permissions CA (EC P-256, self-signed), identity certificates for `operator`,
#   `monitor`, `daemon` and `perception`, the governance document and one permissions document
#   per identity, both S/MIME-signed with the permissions CA.
# Access: only `operator` may write surefoot_command; `monitor` may only read telemetry, probe
# reports and events; `daemon` reads commands and maps and writes the rest; `perception` writes
# the elevation map. With --rogue it also makes `rogue/`: an identity and permissions (allowing
# everything) signed by CAs of its own, which the project's CAs do not trust (for the tests).
# See docs/dds-security.md. Test material only: keys are unencrypted, validity 10 years.
#
# Usage: scripts/dds-security-pki.sh [--rogue] [--domains MIN-MAX] OUTDIR
set -euo pipefail

usage() {
  echo "usage: $0 [--rogue] [--domains MIN-MAX] OUTDIR" >&2
  exit 2
}

rogue=0
domain_min=0
domain_max=230
while [ $# -gt 0 ]; do
  case "$1" in
    --rogue) rogue=1; shift ;;
    --domains)
      [ $# -ge 2 ] || usage
      if [[ ! "$2" =~ ^([0-9]+)-([0-9]+)$ ]] || [ "${BASH_REMATCH[1]}" -gt "${BASH_REMATCH[2]}" ] ||
         [ "${BASH_REMATCH[2]}" -gt 232 ]; then
        echo "$0: --domains $2: expected MIN-MAX with 0 <= MIN <= MAX <= 232" >&2
        exit 2
      fi
      domain_min=${BASH_REMATCH[1]}; domain_max=${BASH_REMATCH[2]}; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "$0: unknown option $1" >&2; usage ;;
    *) break ;;
  esac
done
[ $# -eq 1 ] || usage
command -v openssl > /dev/null || { echo "$0: openssl not found (Debian package openssl)" >&2; exit 1; }

out=$1
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The organisation in every subject; a permissions grant names its identity's full subject.
org="O=Surefoot,C=NL"
days=3650
not_before=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
not_after=$(date -u +%Y-%m-%dT%H:%M:%S -d "+$days days")

# make_ca DIR NAME CN [KEY_USAGE]: DIR/NAME.pem and DIR/NAME_key.pem, a self-signed CA. The
# permissions CA signs documents itself (S/MIME), so it needs digitalSignature as well.
make_ca() {
  openssl ecparam -name prime256v1 -genkey -noout -out "$1/$2_key.pem"
  openssl req -x509 -new -key "$1/$2_key.pem" -sha256 -days "$days" -subj "/C=NL/O=Surefoot/CN=$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,${4:-keyCertSign,cRLSign}" \
    -out "$1/$2.pem"
}

# make_identity DIR NAME CA_CERT CA_KEY: DIR/NAME/{cert,key}.pem with subject CN=NAME.
make_identity() {
  mkdir -p "$1/$2"
  openssl ecparam -name prime256v1 -genkey -noout -out "$1/$2/key.pem"
  openssl req -new -key "$1/$2/key.pem" -subj "/C=NL/O=Surefoot/CN=$2" -out "$work/$2.csr"
  printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' \
    > "$work/$2.ext"
  openssl x509 -req -in "$work/$2.csr" -CA "$3" -CAkey "$4" -set_serial "0x$(openssl rand -hex 8)" \
    -sha256 -days "$days" -extfile "$work/$2.ext" -out "$1/$2/cert.pem" 2> /dev/null
  chmod 600 "$1/$2/key.pem"
}

# sign IN OUT CA_CERT CA_KEY: S/MIME-signs a document (clear text signature, as DDS Security wants).
sign() {
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3" -inkey "$4"
}

domains() {
  echo "<domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>"
}

# topics T...: a <topics> element.
topics() {
  printf '<topics>'
  for t in "$@"; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics>'
}

# grant NAME PUBLISH_TOPICS SUBSCRIBE_TOPICS (space-separated; "" for none): one <grant>.
grant() {
  local rule=""
  [ -n "$2" ] && rule+="<publish>$(topics $2)<partitions><partition>*</partition></partitions></publish>"
  [ -n "$3" ] && rule+="<subscribe>$(topics $3)<partitions><partition>*</partition></partitions></subscribe>"
  cat <<GRANT
    <grant name="$1">
      <subject_name>CN=$1,$org</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>$(domains)${rule}</allow_rule>
      <default>DENY</default>
    </grant>
GRANT
}

permissions() {
  cat <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
$(grant "$1" "$2" "$3")
  </permissions>
</dds>
PERM
}

# ---- the project's PKI ----
make_ca "$out" identity_ca "Surefoot Identity CA"
make_ca "$out" permissions_ca "Surefoot Permissions CA" keyCertSign,cRLSign,digitalSignature

# Governance: only authenticated participants join; Surefoot's topics are access-controlled,
# their discovery and liveliness protected, their data encrypted; RTPS messages are signed.
cat > "$work/governance.xml" <<GOV
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $(domains)
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>surefoot_*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
cp "$work/governance.xml" "$out/governance.xml"
sign "$work/governance.xml" "$out/governance.p7s" "$out/permissions_ca.pem" "$out/permissions_ca_key.pem"

telemetry="surefoot_telemetry surefoot_probe_report surefoot_event"
declare -A publish=(
  [operator]="surefoot_command"
  [monitor]=""
  [daemon]="surefoot_reply $telemetry"
  [perception]="surefoot_elevation_map"
)
declare -A subscribe=(
  [operator]="surefoot_reply $telemetry"
  [monitor]="$telemetry"
  [daemon]="surefoot_command surefoot_elevation_map"
  [perception]=""
)
for id in operator monitor daemon perception; do
  make_identity "$out" "$id" "$out/identity_ca.pem" "$out/identity_ca_key.pem"
  permissions "$id" "${publish[$id]}" "${subscribe[$id]}" > "$out/$id/permissions.xml"
  sign "$out/$id/permissions.xml" "$out/$id/permissions.p7s" "$out/permissions_ca.pem" \
    "$out/permissions_ca_key.pem"
done
chmod 600 "$out/identity_ca_key.pem" "$out/permissions_ca_key.pem"

# ---- a rogue participant: its own CAs, a certificate named like the operator ----
if [ "$rogue" -eq 1 ]; then
  mkdir -p "$out/rogue"
  make_ca "$out/rogue" identity_ca "Rogue Identity CA"
  make_ca "$out/rogue" permissions_ca "Rogue Permissions CA" keyCertSign,cRLSign,digitalSignature
  sign "$work/governance.xml" "$out/rogue/governance.p7s" "$out/rogue/permissions_ca.pem" \
    "$out/rogue/permissions_ca_key.pem"
  make_identity "$out/rogue" operator "$out/rogue/identity_ca.pem" "$out/rogue/identity_ca_key.pem"
  permissions operator "surefoot_*" "surefoot_*" > "$out/rogue/operator/permissions.xml"
  sign "$out/rogue/operator/permissions.xml" "$out/rogue/operator/permissions.p7s" \
    "$out/rogue/permissions_ca.pem" "$out/rogue/permissions_ca_key.pem"
fi
echo "$out"
