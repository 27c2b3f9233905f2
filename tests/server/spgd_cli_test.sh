#!/usr/bin/env bash
# The spgd binary as a process: bad configurations stop start-up naming the key (exit 2, nothing
# stored); a good one serves on 127.0.0.1:0, writes the bound address, and SIGTERM exits 0.
set -euo pipefail
spgd="$1"
work="$(mktemp -d)"
pid=""
cleanup() {
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid"; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

expect_bad() {  # name, yaml, text the message must contain
  printf '%s\n' "$2" > "$work/$1.yaml"
  set +e
  "$spgd" --config "$work/$1.yaml" 2> "$work/$1.err" > /dev/null
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "$1: exit $rc, expected 2"
  grep -q -- "$3" "$work/$1.err" || fail "$1: message lacks '$3': $(cat "$work/$1.err")"
}

expect_bad unknown_key "listen: 127.0.0.1:0
storage: {path: $work/a.db, colour: red}" "storage.colour"
expect_bad bad_listen "listen: nowhere" "listen"
expect_bad bad_object "driver: {kind: mock, object: banana}
storage: {path: $work/b.db}" "driver.object"
expect_bad bad_driver_param "driver: {kind: mock, colour: red}
storage: {path: $work/c.db}" "colour"
expect_bad unknown_driver "driver: {kind: warp}
storage: {path: $work/d.db}" "driver.kind"
[ ! -e "$work/c.db" ] || fail "a bad driver configuration created the storage"
set +e
"$spgd" --config "$work/missing.yaml" 2> /dev/null
rc=$?
set -e
[ "$rc" -ne 0 ] || fail "a missing config file started"

cat > "$work/good.yaml" <<YAML
listen: 127.0.0.1:0
storage: {path: $work/spgd.db}
driver: {kind: mock, object: medium, time_scale: 20}
telemetry: {enabled: false}
YAML
"$spgd" --config "$work/good.yaml" --address-file "$work/address" > "$work/log" 2>&1 &
pid=$!
for _ in $(seq 600); do [ -s "$work/address" ] && break; sleep 0.1; done
[ -s "$work/address" ] || fail "no address file: $(cat "$work/log")"
grep -Eq '^127\.0\.0\.1:[0-9]+$' "$work/address" || fail "bad address '$(cat "$work/address")'"
[ "$(cut -d: -f2 "$work/address")" != "0" ] || fail "port 0 reported"
kill -TERM "$pid"
set +e
wait "$pid"
rc=$?
set -e
pid=""
[ "$rc" -eq 0 ] || fail "SIGTERM: exit $rc: $(cat "$work/log")"
grep -q "gripper vented" "$work/log" || fail "no vent on SIGTERM: $(cat "$work/log")"
[ -s "$work/spgd.db" ] || fail "no storage written"
echo "spgd CLI checks passed"
