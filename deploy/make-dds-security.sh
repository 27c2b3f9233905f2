#!/bin/sh
# A TEST keystore for spgd's secure DDS telemetry (docs/security-dds.md), made with Debian's openssl
# only: an identity CA, a permissions CA, identities and signed (S/MIME) permissions for spgd and
# for subscribers, and one signed governance document (authenticated join, encrypted topics).
#   deploy/make-dds-security.sh OUT_DIR [DOMAIN_ID]
# Identities (OUT_DIR/<name>.pem, <name>.key, permissions-<name>.p7s):
#   spgd    publishes every spg topic, reads spg_gripper_state (the daemon)
#   reader  subscribes to every spg topic         (an authorised spg-telemetry)
#   nostate subscribes to spg_operation_event only (authenticated, but not granted the state topic)
#   rogue   identity from another CA (OUT_DIR/rogue_ca.pem), permissions from our permissions CA
#   forged  identity from our CA, permissions granting everything but signed by the other CA
#           (with governance-rogue.p7s, the same governance signed by the other CA)
# The CA keys are left in OUT_DIR unencrypted: a test keystore. For a real cell keep the CA keys
# offline and make one identity per host (the same commands, other subject names).
set -eu
out=${1:?usage: make-dds-security.sh OUT_DIR [DOMAIN_ID]}
domain=${2:-0}
org="spg-test"
mkdir -p "$out"
cd "$out"
umask 077

ca() {  # ca NAME CN: a self-signed EC P-256 CA certificate NAME.pem with its key NAME.key
  openssl req -x509 -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -days 3650 -subj "/O=$org/CN=$2" -keyout "$1.key" -out "$1.pem" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" \
    2>/dev/null
}

identity() {  # identity NAME CA: an EC P-256 key NAME.key and a certificate NAME.pem from CA
  openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -sha256 \
    -subj "/O=$org/CN=$1" -keyout "$1.key" -out "$1.csr" 2>/dev/null
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' >"$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key" -CAcreateserial -days 3650 \
    -sha256 -extfile "$1.ext" -out "$1.pem" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}

sign() {  # sign IN OUT CA: S/MIME (PKCS#7, text) signature of IN by CA, as DDS Security reads it
  openssl smime -sign -text -in "$1" -out "$2" -signer "$3.pem" -inkey "$3.key"
}

domains="<domains><id_range><min>$domain</min><max>$domain</max></id_range></domains>"

cat >governance.xml <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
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

# rule VERB "TOPIC...": a <publish> or <subscribe> element for the topics ("" for none)
rule() {
  [ -n "$2" ] || return 0
  printf '<%s><topics>' "$1"
  for t in $2; do printf '<topic>%s</topic>' "$t"; done
  printf '</topics></%s>' "$1"
}

# permissions NAME "PUBLISH TOPICS" "SUBSCRIBE TOPICS": the grant of CN=NAME (default DENY)
permissions() {
  name=$1
  allowed="$(rule publish "$2")$(rule subscribe "$3")"
  cat >"permissions-$name.xml" <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=$org</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2036-01-01T00:00:00</not_after></validity>
      <allow_rule>
        $domains
        $allowed
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

ca identity_ca "spg test identity CA"
ca permissions_ca "spg test permissions CA"
ca rogue_ca "not the spg identity CA"
for n in spgd reader nostate forged; do identity "$n" identity_ca; done
identity rogue rogue_ca

sign governance.xml governance.p7s permissions_ca
set -f  # topic patterns are not file names
# spgd reads its own state topic too: the duplicate gripper_id detection (docs/security-dds.md).
permissions spgd "spg_* rt/spg/*" "spg_gripper_state"
permissions reader "" "spg_* rt/spg/*"
permissions nostate "" "spg_operation_event"
permissions rogue "" "*"
permissions forged "" "*"
set +f
for n in spgd reader nostate rogue; do
  sign "permissions-$n.xml" "permissions-$n.p7s" permissions_ca
done
sign permissions-forged.xml permissions-forged.p7s rogue_ca
sign governance.xml governance-rogue.p7s rogue_ca  # for participants that trust the other CA
rm -f ./*.srl
echo "DDS Security test keystore in $(pwd) (domain $domain)"
