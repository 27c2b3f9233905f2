#!/usr/bin/env bash
# deploy/spgd.service checked offline by systemd-analyze (no systemd as PID 1 needed):
#  1. `systemd-analyze verify` on a copy whose ExecStart is the built spgd (the unit names
#     /usr/local/bin/spgd, absent before installation; nothing else is changed): exit 0 and not
#     one warning (verify exits 0 on an unknown key or a bad address and only warns).
#  2. `systemd-analyze security --offline=true`: systemd's reading of the network confinement,
#     IPAddressDeny= "allow list with only localhost entries", no AF_PACKET / AF_NETLINK sockets.
#  3. Negative controls, so that the checks can fail: a bad IPAddressAllow= value warns, and a copy
#     without the IPAddress lines is not read as localhost-only.
# What this does not test: that the kernel drops the packets (cgroup BPF under a running systemd).
# Exit 0 pass, 1 fail, 77 skipped (no systemd-analyze).
#   check_systemd_unit.sh UNIT SPGD
set -euo pipefail
unit="$1"
spgd="$2"
command -v systemd-analyze >/dev/null || { echo "SKIP: systemd-analyze not installed"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

copy="$work/spgd.service"
sed "s|^ExecStart=/usr/local/bin/spgd |ExecStart=$spgd |" "$unit" >"$copy"
grep -q "^ExecStart=$spgd " "$copy" || fail "no ExecStart=/usr/local/bin/spgd line in $unit"
[ "$(diff "$unit" "$copy" | grep -c '^[<>]')" -eq 2 ] || fail "the copy differs by more than ExecStart"

verify() {  # verify FILE: systemd-analyze verify's exit code; its output in $work/verify.txt
  set +e
  systemd-analyze verify "$1" >"$work/verify.txt" 2>&1
  local rc=$?
  set -e
  return $rc
}
verify "$copy" || fail "systemd-analyze verify: $(cat "$work/verify.txt")"
[ ! -s "$work/verify.txt" ] || fail "systemd-analyze verify warns: $(cat "$work/verify.txt")"
echo "ok: systemd-analyze verify, no warning ($(systemd-analyze --version | head -1))"

systemd-analyze security --offline=true "$copy" >"$work/security.txt" 2>&1 ||
  fail "systemd-analyze security: $(cat "$work/security.txt")"
line() { grep -E "^. $1 " "$work/security.txt" || true; }
line "IPAddressDeny=" | grep -q "allow list with only localhost entries" ||
  fail "IPAddressDeny= not read as localhost-only: $(line IPAddressDeny=)"
for fam in "RestrictAddressFamilies=~AF_PACKET" "RestrictAddressFamilies=~AF_NETLINK"; do
  line "$fam" | grep -q "^✓" || fail "$fam: $(line "$fam")"
done
echo "ok: $(line IPAddressDeny= | tr -s ' ')"
echo "ok: $(line RestrictAddressFamilies=~AF_PACKET | tr -s ' ')"

# Negative controls.
sed 's|^IPAddressAllow=localhost$|IPAddressAllow=localhost not-an-address|' "$copy" >"$work/bad.service"
if verify "$work/bad.service" && [ ! -s "$work/verify.txt" ]; then
  fail "negative control: a bad IPAddressAllow= passed verify without a warning"
fi
grep -q "Address prefix is invalid" "$work/verify.txt" ||
  fail "negative control: unexpected verify output: $(cat "$work/verify.txt")"
grep -v '^IPAddress' "$copy" >"$work/open.service"
systemd-analyze security --offline=true "$work/open.service" >"$work/security.txt" 2>&1 || true
line "IPAddressDeny=" | grep -q "only localhost" &&
  fail "negative control: a unit without IPAddressDeny= read as localhost-only"
echo "ok: negative controls (bad address warned; no IPAddress lines: $(line IPAddressDeny= | tr -s ' '))"
