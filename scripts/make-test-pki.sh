#!/usr/bin/env bash
# Makes a TEST public-key infrastructure for adcc's DDS Security profile (docs/service.md,
# "DDS Security"): one CA that is both identity CA and permissions CA, an identity (cert + key)
# for each of `server`, `client_a`, `client_b`, a governance document and one permissions
# document per identity, both S/MIME-signed by the CA. openssl only.
#
#   scripts/make-test-pki.sh OUT_DIR [IDENTITY...]    # default identities: server client_a client_b
#
# Files (deterministic names; an existing file is kept, so a second run changes nothing):
#   ca.pem ca_key.pem                 the CA (identity CA = permissions CA)
#   <id>_cert.pem <id>_key.pem        identity of <id>, subject "CN=<id>,O=adcc test"
#   governance.xml governance.p7s     the governance document and its signed form
#   <id>_permissions.xml .p7s         what <id> may publish and subscribe (signed form)
# Keys are unencrypted and the CA key sits next to the certificates: for tests and trials only.
# A client identity <id> reads results and scene replies only in partition adcc.c.<id> and
# writes its requests, cancels and uploads only there; `server` reads all of adcc.c.* and
# writes results and replies in every adcc.c.* partition.
set -euo pipefail
umask 077

if [[ $# -lt 1 ]]; then
  echo "usage: $0 OUT_DIR [IDENTITY...]" >&2
  exit 2
fi
command -v openssl > /dev/null || {
  echo "$0: openssl is not installed (apt-get install openssl)" >&2
  exit 1
}
OUT=$1
shift
IDS=("$@")
[[ ${#IDS[@]} -gt 0 ]] || IDS=(server client_a client_b)
for id in "${IDS[@]}"; do
  [[ $id =~ ^[A-Za-z0-9_-]{1,48}$ ]] || {
    echo "$0: identity '$id': use 1-48 letters, digits, '_' or '-' (it names a DDS partition)" >&2
    exit 2
  }
done
mkdir -p "$OUT"
cd "$OUT"

# Validity: a fixed window, so that documents do not depend on the day they were made.
NOT_BEFORE=2020-01-01T00:00:00
NOT_AFTER=2099-12-31T23:59:59
# Cyclone accepts domain ids 0-230 in these documents.
DOMAINS="<domains><id_range><min>0</min><max>230</max></id_range></domains>"

# The CA: EC P-256 (the curve Cyclone's authentication plugin supports, with RSA-2048).
if [[ ! -s ca.pem || ! -s ca_key.pem ]]; then
  openssl ecparam -name prime256v1 -genkey -noout -out ca_key.pem
  openssl req -x509 -new -key ca_key.pem -sha256 -days 36500 -subj "/O=adcc test/CN=adcc test CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out ca.pem 2> /dev/null
fi

for id in "${IDS[@]}"; do
  if [[ ! -s ${id}_cert.pem || ! -s ${id}_key.pem ]]; then
    openssl ecparam -name prime256v1 -genkey -noout -out "${id}_key.pem"
    openssl req -new -key "${id}_key.pem" -subj "/O=adcc test/CN=${id}" -out "${id}.csr"
    # A serial from the name: deterministic, and distinct per identity.
    serial=0x$(printf '%s' "$id" | openssl dgst -sha1 -r | cut -c1-16)
    openssl x509 -req -in "${id}.csr" -CA ca.pem -CAkey ca_key.pem -set_serial "$serial" -days 36500 -sha256 \
      -out "${id}_cert.pem" 2> /dev/null
    rm -f "${id}.csr"
  fi
done

# Governance: nobody without a CA-signed identity joins; discovery and liveliness messages are
# encrypted; every adcc topic has read and write access control and encrypted payloads (results
# are confidential from anyone on the wire, not only from DDS participants).
cat > governance.xml.new << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      ${DOMAINS}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>adcc/*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

# Permissions. Topics without a <partitions> element are allowed in the default partition only.
permissions() {
  local id=$1 allow
  if [[ $id == server ]]; then
    allow="
        <publish>
          <topics><topic>adcc/scene_status</topic><topic>adcc/server_status</topic></topics>
        </publish>
        <publish>
          <topics><topic>adcc/check_result</topic><topic>adcc/scene_reply</topic></topics>
          <partitions><partition>adcc.c.*</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>adcc/check_request</topic><topic>adcc/cancel</topic><topic>adcc/scene_upload</topic></topics>
          <partitions><partition>adcc.c.*</partition></partitions>
        </subscribe>"
  else
    allow="
        <publish>
          <topics><topic>adcc/check_request</topic><topic>adcc/cancel</topic><topic>adcc/scene_upload</topic></topics>
          <partitions><partition>adcc.c.${id}</partition></partitions>
        </publish>
        <subscribe>
          <topics><topic>adcc/check_result</topic><topic>adcc/scene_reply</topic></topics>
          <partitions><partition>adcc.c.${id}</partition></partitions>
        </subscribe>
        <subscribe>
          <topics><topic>adcc/scene_status</topic><topic>adcc/server_status</topic></topics>
        </subscribe>"
  fi
  cat << EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="${id}">
      <subject_name>CN=${id},O=adcc test</subject_name>
      <validity><not_before>${NOT_BEFORE}</not_before><not_after>${NOT_AFTER}</not_after></validity>
      <allow_rule>
        ${DOMAINS}${allow}
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

# Signs $1.xml into $1.p7s when the document changed (or was never signed).
sign() {
  local doc=$1
  if [[ -s $doc.xml.new ]] && cmp -s "$doc.xml.new" "$doc.xml" && [[ -s $doc.p7s ]]; then
    rm -f "$doc.xml.new"
    return
  fi
  mv "$doc.xml.new" "$doc.xml"
  openssl smime -sign -in "$doc.xml" -text -out "$doc.p7s" -signer ca.pem -inkey ca_key.pem
}

sign governance
for id in "${IDS[@]}"; do
  permissions "$id" > "${id}_permissions.xml.new"
  sign "${id}_permissions"
done
chmod 0644 ./*.pem ./*.xml ./*.p7s
chmod 0600 ./*_key.pem
echo "test PKI in $(pwd): ca.pem, governance.p7s, $(printf '%s_{cert,key,permissions}.* ' "${IDS[@]}")"
