#!/usr/bin/env bash
# package.deb: builds the Debian packages of this build with CPack (cmake/packaging.cmake), checks
# their metadata and contents with dpkg-deb, installs them with dpkg -i into a scratch root with its
# own dpkg database (dpkg --root; the machine's own packages are untouched, so their dependencies
# are not checked there: --force-depends), runs the installed spgd with the installed configuration
# (only its listen address and storage path changed) and the installed spgctl against it, then
# removes (configuration kept) and purges (configuration gone) the package.
# Usage: check_deb.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build=$1
scratch=$2
rm -rf "$scratch"
mkdir -p "$scratch"
fail() { echo "package.deb: FAIL: $*" >&2; exit 1; }

(cd "$scratch" && cpack --config "$build/CPackConfig.cmake" -B "$scratch/out" >cpack.log 2>&1) ||
  { tail -n 40 "$scratch/cpack.log"; fail "cpack"; }
runtime=$(ls "$scratch"/out/spg_*.deb)
dev=$(ls "$scratch"/out/spg-dev_*.deb)
echo "packages: $(basename "$runtime") $(basename "$dev")"

# Metadata: the name, and dependencies from dpkg-shlibdeps on the libraries spgd links.
[[ $(dpkg-deb -f "$runtime" Package) == spg ]] || fail "Package is not spg"
depends=$(dpkg-deb -f "$runtime" Depends)
echo "Depends: $depends"
for lib in 'libgrpc\+\+1' 'libprotobuf[0-9]' 'libddsc0' 'libsqlite3-0' 'libyaml-cpp0' \
           'libopencv-videoio'; do  # the last from the camera module
  grep -Eq "(^|, )$lib" <<<"$depends" || fail "Depends lacks $lib"
done
dpkg-deb -e "$runtime" "$scratch/control"
grep -qx /etc/spgd/spgd.yaml "$scratch/control/conffiles" || fail "spgd.yaml is not a conffile"

# Contents.
contents=$(dpkg-deb -c "$runtime" | awk '{print $6}')
for f in ./usr/bin/spgd ./usr/bin/spgctl ./usr/bin/spg-telemetry \
         ./usr/lib/systemd/system/spgd.service ./etc/spgd/spgd.yaml \
         ./etc/spgd/cyclonedds-loopback.xml ./usr/share/doc/spg/README.md \
         ./usr/share/doc/spg/method.md; do
  grep -qx -- "$f" <<<"$contents" || fail "$f missing from $(basename "$runtime")"
done
# The camera module, where spgd looks for it (docs/hardware-camera.md): <bin>/../<libdir>/spg/modules.
grep -Eq -- '^\./usr/lib(/[^/]+)?/spg/modules/libspg_videoio\.so$' <<<"$contents" ||
  fail "the camera module libspg_videoio.so is missing from $(basename "$runtime")"
dev_contents=$(dpkg-deb -c "$dev" | awk '{print $6}')
for pattern in '/cmake/spg/spgConfig\.cmake$' '/include/spg/client/client\.hpp$' \
               '/include/spg/v1/gripper\.grpc\.pb\.h$' '/spg/proto/spg/v1/gripper\.proto$' \
               '/libspg_client\.a$'; do
  grep -Eq -- "$pattern" <<<"$dev_contents" || fail "nothing matching $pattern in spg-dev"
done

# Installed into the scratch root.
root=$scratch/root
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates"
touch "$root/var/lib/dpkg/status"
rootdpkg() { dpkg --root="$root" --force-not-root --force-depends --log=/dev/null "$@"; }
rootdpkg -i "$runtime" "$dev" >"$scratch/dpkg-install.log" 2>&1 ||
  { cat "$scratch/dpkg-install.log"; fail "dpkg -i"; }
[[ $(dpkg-query --root="$root" -W -f='${Status}' spg) == "install ok installed" ]] ||
  fail "spg is not installed in the scratch root"
grep -q "^ExecStart=/usr/bin/spgd --config /etc/spgd/spgd.yaml" \
  "$root/usr/lib/systemd/system/spgd.service" || fail "the unit does not start /usr/bin/spgd"
config=$root/etc/spgd/test.yaml   # beside the shipped one: its relative DDS config resolves there
sed -e 's|^listen: .*|listen: 127.0.0.1:0|' -e "s|^  path: .*|  path: $scratch/spgd.db|" \
  "$root/etc/spgd/spgd.yaml" >"$config"
"$root/usr/bin/spgd" --config "$config" --address-file "$scratch/address" >"$scratch/spgd.log" 2>&1 &
pid=$!
trap 'kill "$pid" 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do
  [[ -s "$scratch/address" ]] && break
  kill -0 "$pid" 2>/dev/null || { cat "$scratch/spgd.log"; fail "packaged spgd exited"; }
  sleep 0.1
done
[[ -s "$scratch/address" ]] || fail "packaged spgd wrote no address in 10 s"
info=$("$root/usr/bin/spgctl" --address "$(cat "$scratch/address")" --timeout 10 info)
echo "$info" | head -n 5
grep -q "mock" <<<"$info" || fail "spgctl info does not name the mock driver"
kill -TERM "$pid"
wait "$pid" || fail "packaged spgd exited with status $? on SIGTERM"
trap - EXIT

# Removal keeps the admin's configuration (a conffile); purging removes it too.
rm -f "$config"
rootdpkg -r spg spg-dev >"$scratch/dpkg-remove.log" 2>&1 ||
  { cat "$scratch/dpkg-remove.log"; fail "dpkg -r"; }
[[ ! -e "$root/usr/bin/spgd" && ! -e "$root/usr/lib/systemd/system/spgd.service" ]] ||
  fail "dpkg -r left the binaries or the unit"
[[ -e "$root/etc/spgd/spgd.yaml" ]] || fail "dpkg -r removed the configuration (a conffile)"
rootdpkg --purge spg >"$scratch/dpkg-purge.log" 2>&1 || { cat "$scratch/dpkg-purge.log"; fail "purge"; }
[[ ! -e "$root/etc/spgd/spgd.yaml" ]] || fail "dpkg --purge left /etc/spgd/spgd.yaml"
echo "package.deb: passed"
