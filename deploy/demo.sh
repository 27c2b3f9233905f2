#!/usr/bin/env bash
# The newcomer's main command: installs the dependencies, builds with the default preset, starts
# spgd on the mock gripper (the shipped deploy/spgd.yaml, but a temporary storage and a free
# loopback port), then runs the job with spgctl: info, fit the SPA model from the study's table,
# sense the object's stiffness (profile table and classification), grasp to 1.0 N in closed loop,
# plot the profile to a PNG, release; stops the daemon by its pid and says where the results are.
#
#   bash deploy/demo.sh            # results in a fresh folder under ${TMPDIR:-/tmp}
#   SPG_DEMO_OUT=dir bash deploy/demo.sh
#   SPG_DEMO_BUILD_DIR=build/x bash deploy/demo.sh   # use an existing build, skip set-up and build
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"

if [ -n "${SPG_DEMO_BUILD_DIR:-}" ]; then
  build="$(cd "$SPG_DEMO_BUILD_DIR" && pwd)"   # an existing build: no set-up, no build
else
  bash deploy/setup.sh
  cmake --preset default
  cmake --build --preset default
  build="$root/build/default"
fi
spgd="$build/server/daemon/spgd"
spgctl="$build/clients/spgctl/spgctl"
for exe in "$spgd" "$spgctl"; do
  [ -x "$exe" ] || { echo "demo.sh: $exe was not built" >&2; exit 1; }
done

out="${SPG_DEMO_OUT:-$(mktemp -d "${TMPDIR:-/tmp}/spg-demo-XXXXXX")}"
mkdir -p "$out"
# The shipped config with a temporary storage, a free port and absolute paths for its files.
sed -e "s|^\([[:space:]]*path:\).*|\1 $out/spgd.db|" \
    -e "s|^listen:.*|listen: 127.0.0.1:0|" \
    -e "s|^\([[:space:]]*config:\)[[:space:]]*\([^/#[:space:]][^#[:space:]]*\)|\1 $root/deploy/\2|" \
    deploy/spgd.yaml > "$out/spgd.yaml"

echo "== starting spgd (log: $out/spgd.log)"
"$spgd" --config "$out/spgd.yaml" --address-file "$out/spgd.address" >"$out/spgd.log" 2>&1 &
spgd_pid=$!

stop_daemon() {
  if kill -0 "$spgd_pid" 2>/dev/null; then
    kill -TERM "$spgd_pid" 2>/dev/null || true
    for _ in $(seq 1 100); do  # at most 10 s
      kill -0 "$spgd_pid" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$spgd_pid" 2>/dev/null; then
      echo "demo.sh: spgd (pid $spgd_pid) did not stop on SIGTERM; killing it" >&2
      kill -KILL "$spgd_pid" 2>/dev/null || true
    fi
  fi
  wait "$spgd_pid" 2>/dev/null || true
}
trap stop_daemon EXIT

for _ in $(seq 1 300); do  # at most 30 s
  [ -s "$out/spgd.address" ] && break
  if ! kill -0 "$spgd_pid" 2>/dev/null; then
    echo "demo.sh: spgd exited before serving:" >&2
    cat "$out/spgd.log" >&2
    exit 1
  fi
  sleep 0.1
done
[ -s "$out/spgd.address" ] || { echo "demo.sh: spgd never wrote its address" >&2; exit 1; }
address="$(tr -d '[:space:]' < "$out/spgd.address")"
echo "   spgd pid $spgd_pid serving on $address"

ctl() { "$spgctl" --address "$address" --timeout 120 "$@"; }

echo; echo "== spgctl info"
ctl info
echo; echo "== spgctl fit-model --table tests/data/spa_calibration_srt_m3064.csv --activate"
ctl fit-model --table "$root/tests/data/spa_calibration_srt_m3064.csv" --activate \
  --name "study table" | tee "$out/model.txt"
echo; echo "== spgctl sense   (the study's sweep 0..100 kPa)"
ctl sense | tee "$out/profile.txt"
ctl --json profiles show > "$out/profile.json"
echo; echo "== spgctl grasp --force 1.0 --closed-loop"
ctl grasp --force 1.0 --closed-loop | tee "$out/grasp.txt"
echo; echo "== spgctl plot latest --out $out/profile.png"
ctl plot latest --out "$out/profile.png"
echo; echo "== spgctl release"
ctl release
echo; echo "== stopping spgd (pid $spgd_pid)"
stop_daemon
trap - EXIT

echo
echo "Results in $out:"
echo "  model.txt     the SPA model fitted from the study's calibration table"
echo "  profile.txt   the stiffness profile table and its classification"
echo "  profile.json  the same profile as proto3 JSON"
echo "  grasp.txt     the closed-loop grasp to 1.0 N"
echo "  profile.png   force and stiffness over deformation with the templates overlaid"
echo "  spgd.yaml, spgd.log, spgd.db   the daemon's config, log and storage"
