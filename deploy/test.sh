#!/usr/bin/env bash
# Sets up (Debian packages), builds and runs the whole test suite. Fails loudly on any failure.
#   1. the default build and every ctest (unit, integration, DDS, interop, lint, accuracy, benches
#      briefly);
#   2. fuzzing: every parser of outside input for SPG_FUZZ_SECONDS each, SPG_FUZZ_JOBS at a time
#      (default: the number of cores; docs/fuzzing.md);
#   3. the unit and integration tests again under AddressSanitizer + UBSan (preset asan; any
#      report, leak included, of any instrumented process fails the stage);
#   4. the actuation owner, the procedures, the domain and the storage's operation-log writer
#      driven from several threads without gRPC under ThreadSanitizer (preset tsan).
# SPG_FUZZ_SECONDS=0, SPG_ASAN=0 or SPG_TSAN=0 skip a stage; SPG_PRESET picks stage 1's preset.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${SPG_PRESET:-default}"
jobs="$(nproc)"
stage() { echo; echo "=== deploy/test.sh: $* ($(date -u +%H:%M:%S))"; }
# Stages 2-4 build with line tables only (-g1): enough for file:line in every sanitizer and fuzzer
# report, at less compile time and disk than full debug information. Stage 1 keeps the
# presets' flags.
lines_only=(-DCMAKE_C_FLAGS_DEBUG=-g1 -DCMAKE_CXX_FLAGS_DEBUG=-g1
            "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
            "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG")

bash deploy/setup.sh

stage "1/4 build and test, preset $preset"
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$jobs"
ctest --preset "$preset" -j "$jobs"

fuzz_seconds="${SPG_FUZZ_SECONDS:-20}"
if [[ "$fuzz_seconds" != 0 ]]; then
  stage "2/4 fuzz every parser ${fuzz_seconds} s"
  cmake --preset fuzz "${lines_only[@]}"
  cmake --build --preset fuzz -j "$jobs"
  tests/fuzz/run.sh build/fuzz "$fuzz_seconds"
fi

if [[ "${SPG_ASAN:-1}" != 0 ]]; then
  stage "3/4 unit and integration tests under ASan + UBSan"
  cmake --preset asan "${lines_only[@]}"
  cmake --build --preset asan -j "$jobs"
  # Every instrumented process (test programs, and the spgd, spgctl and spg-telemetry they start,
  # whose stderr goes to their own logs) writes its reports to one folder: any file there fails.
  reports="$PWD/build/asan/sanitizer-reports"
  rm -rf "$reports" && mkdir -p "$reports"
  # Lint and the package test check the tree, not the code's behaviour: they ran in stage 1.
  asan_status=0
  ASAN_OPTIONS="log_path=$reports/asan" UBSAN_OPTIONS="log_path=$reports/ubsan" \
    ctest --preset asan -j "$jobs" -L "unit|integration" -E "^lint\.|^package\." || asan_status=$?
  if compgen -G "$reports/*" >/dev/null; then
    echo "sanitizer reports (one file per process, in $reports):" >&2
    for r in "$reports"/*; do echo "--- $r" >&2; cat "$r" >&2; done
    asan_status=1
  fi
  [[ $asan_status -eq 0 ]] || { echo "stage 3 failed" >&2; exit 1; }
fi

if [[ "${SPG_TSAN:-1}" != 0 ]]; then
  stage "4/4 actuation owner, procedures, domain and operation-log writer under TSan"
  cmake --preset tsan "${lines_only[@]}"
  cmake --build --preset tsan -j "$jobs" --target spg_procedures_test spg_domain_test \
    test_storage_oplog
  # The tests of tests/procedures and tests/domain and the storage's write-behind operation log
  # (the only targets built here).
  ctest --preset tsan -j "$jobs" -R "^(Stop|Failure|Motion|DomainTest|DomainOplog|OplogDb)\."
fi
stage "all stages passed"
