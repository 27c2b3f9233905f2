#!/usr/bin/env bash
# Makes a test PKI for spgd's gRPC TLS with the openssl CLI (docs/security.md), into DIR:
#   ca.crt ca.key                 the test CA
#   server.crt server.key         spgd's certificate, SAN IP:127.0.0.1 and DNS:localhost
#   <name>.crt <name>.key         a client certificate per identity, CN=<name>
#                                 (default identities: observer-1 operator-1 admin-1)
#   wrong-ca.crt wrong-ca.key     a second CA that spgd does not trust
#   rogue.crt rogue.key           a client certificate (CN=operator-1) signed by the wrong CA
#   tokens.txt                    a token file (NAME ROLE sha256:HEX) for the same identities
#   <name>.token                  each identity's bearer token (keep it secret; mode 600)
# Usage: make-test-certs.sh DIR [NAME:ROLE ...]. EC P-256 keys, 30 days: for tests and trials,
# not for production (use your site's CA there).
set -euo pipefail
dir="${1:?usage: make-test-certs.sh DIR [NAME:ROLE ...]}"
shift
identities=("$@")
[ ${#identities[@]} -gt 0 ] || identities=(observer-1:observer operator-1:operator admin-1:admin)
mkdir -p "$dir"
cd "$dir"
umask 077
days=30

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; }

ca() {  # name, subject
  key "$1.key"
  openssl req -x509 -new -key "$1.key" -subj "$2" -days "$days" -sha256 -out "$1.crt" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign"
}

signed() {  # name, subject, ca, extensions
  key "$1.key"
  openssl req -new -key "$1.key" -subj "$2" -out "$1.csr"
  printf '%s\n' "$4" > "$1.ext"
  openssl x509 -req -in "$1.csr" -CA "$3.crt" -CAkey "$3.key" -CAcreateserial -days "$days" \
    -sha256 -extfile "$1.ext" -out "$1.crt" 2>/dev/null
  rm -f "$1.csr" "$1.ext"
}

client_ext="basicConstraints=CA:FALSE
keyUsage=critical,digitalSignature
extendedKeyUsage=clientAuth"

ca ca "/CN=spg test CA"
ca wrong-ca "/CN=spg wrong CA"
signed server "/CN=localhost" ca "basicConstraints=CA:FALSE
keyUsage=critical,digitalSignature,keyEncipherment
extendedKeyUsage=serverAuth
subjectAltName=IP:127.0.0.1,DNS:localhost"

: > tokens.txt
echo "# NAME ROLE sha256:HEX (made by make-test-certs.sh)" >> tokens.txt
for entry in "${identities[@]}"; do
  name="${entry%%:*}"
  role="${entry#*:}"
  signed "$name" "/CN=$name" ca "$client_ext
subjectAltName=DNS:$name.spg.invalid"
  openssl rand -hex 32 | tr -d '\n' > "$name.token"
  hash=$(openssl dgst -sha256 -r "$name.token" | cut -d' ' -f1)
  echo "$name $role sha256:$hash" >> tokens.txt
done
signed rogue "/CN=operator-1" wrong-ca "$client_ext"
chmod 644 ./*.crt tokens.txt
echo "make-test-certs.sh: CA, server and ${#identities[@]} client identities in $dir"
