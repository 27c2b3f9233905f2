#!/usr/bin/env bash
# spgd refuses plaintext on a non-loopback address at start-up: exit 2, a message naming listen,
# plaintext and insecure: true, and nothing bound or stored (the storage file is not created).
# Never binds anything but loopback: the refused config is never served.
set -euo pipefail
spgd="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cat > "$work/open.yaml" <<YAML
listen: 0.0.0.0:0
storage: {path: $work/spgd.db}
driver: {kind: mock}
YAML
set +e
timeout 60 "$spgd" --config "$work/open.yaml" --address-file "$work/address" \
  > "$work/out" 2> "$work/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc, expected 2: $(cat "$work/err")"
grep -q "listen: plaintext gRPC on '0.0.0.0:0' is refused" "$work/err" || fail "$(cat "$work/err")"
grep -q "insecure: true" "$work/err" || fail "no hint: $(cat "$work/err")"
[ ! -e "$work/spgd.db" ] || fail "the storage was created"
[ ! -e "$work/address" ] || fail "an address was published"
echo "ok: plaintext on 0.0.0.0 refused before binding"
