#!/usr/bin/env bash
# lint.clang-tidy: clang-tidy (the project's .clang-tidy) over the project's shipped translation
# units in the build's compile_commands.json, and over the project's headers they include. Generated
# code (.pb.cc, .grpc.pb.cc, idlc output, configured sources) lives in the build tree: not checked.
# Scope: everything outside tests/, plus the shared test-support library (tests/support/src). The
# test cases themselves (140 of the 255 tracked C++ sources, over half the time) are not checked
# here; they are still compiled with warnings as errors and run under ASan, UBSan and TSan.
# Needs a built tree (the generated headers). Fails if clang-tidy reports anything.
# Usage: clang_tidy.sh CLANG_TIDY SOURCE_DIR BUILD_DIR JOBS
set -euo pipefail
clang_tidy=$1
src=$(cd "$2" && pwd -P)
build=$(cd "$3" && pwd -P)
jobs=$4
. "$(dirname "$0")/cpp_files.sh"
db=$build/compile_commands.json
if [ ! -f "$db" ]; then
  echo "lint.clang-tidy: no $db (configure first)" >&2
  exit 1
fi
# Translation units: the tracked shipped sources (see Scope above) that the build compiles.
mapfile -t tus < <(spg_cpp_files '*.cpp' '*.cc' |
  awk '!/^tests\// || /^tests\/support\/src\//' | sed "s|^|$src/|" |
  grep -Fx -f <(/usr/bin/python3 -c 'import json, sys
for e in json.load(open(sys.argv[1])): print(e["file"])' "$db"))
if [ ${#tus[@]} -eq 0 ]; then
  echo "lint.clang-tidy: none of the tracked sources is in $db" >&2
  exit 1
fi
# Headers: those under the top-level folders that hold the project's own headers.
quote() { sed 's/[][\\.*^$()+?{}|]/\\&/g' <<<"$1"; }
mapfile -t dirs < <(spg_cpp_files '*.hpp' '*.h' | cut -d/ -f1 | sort -u)
header_filter="^$(quote "$src")/($(IFS='|'; echo "${dirs[*]}"))/"
"$clang_tidy" --version | head -n 1
echo "lint.clang-tidy: ${#tus[@]} translation units, $jobs jobs, headers matching $header_filter"

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
start=$SECONDS
# One clang-tidy per file; its report goes to a file of its own, its status to the name.
printf '%s\0' "${tus[@]}" | xargs -0 -P "$jobs" -I{} bash -c '
  log=$1/$(echo "$4" | tr / _)
  t0=$SECONDS
  if "$2" -p "$3" --quiet --warnings-as-errors="*" --header-filter="$5" "$4" >"$log" 2>&1; then
    s=ok
  else
    s=FAIL
  fi
  mv "$log" "$log.$s"
  echo "$s $((SECONDS - t0)) s ${4#$6/}"' _ "$out" "$clang_tidy" "$build" {} "$header_filter" "$src"
mapfile -t failed < <(cd "$out" && ls -- *.FAIL 2>/dev/null || true)
for f in "${failed[@]}"; do
  grep -v ' warnings\? generated\.$' "$out/$f" || true
done
echo "lint.clang-tidy: ${#tus[@]} files in $((SECONDS - start)) s, ${#failed[@]} with findings"
[ ${#failed[@]} -eq 0 ]
