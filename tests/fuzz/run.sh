#!/usr/bin/env bash
# Bounded fuzzing: tests/fuzz/run.sh <build-dir> <seconds-per-target> [target ...]
# For each target (default: all): replays tests/fuzz/regressions/<target>/ once, then fuzzes for
# <seconds> from a temporary copy of tests/fuzz/corpus/<target>/ (the tree is never written).
# SPG_FUZZ_JOBS targets run at a time (default: the number of cores).
# Any crash, sanitizer report, leak, timeout or out-of-memory fails the script; the reproducer's
# path is printed and the work folder is kept. Extra libFuzzer flags: SPG_FUZZ_ARGS.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
if [[ $# -lt 2 ]]; then
  echo "usage: $0 <build-dir> <seconds-per-target> [target ...]" >&2
  exit 2
fi
build="$1"
seconds="$2"
shift 2
all=(calibration_csv spa_model compression_csv stereo_calibration replay_csv daemon_config
     driver_params requests)
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=("${all[@]}")
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || { echo "seconds must be >= 1" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/spg-fuzz.XXXXXX")"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
# Per input: 10 s is a hang; 2 GiB RSS or a single 512 MiB allocation is unbounded memory.
limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512)
failed=()

# Where a target's binary, seed corpus and kept regressions live: tests/fuzz/{corpus,regressions}/<t>
# for the parsers; its own folder tests/fuzz_<t>/ for the gRPC requests.
locate() {
  if [[ -d "$here/../fuzz_$1" ]]; then
    bin="$build/tests/fuzz_$1/fuzz_$1" corpus="$here/../fuzz_$1/corpus"
    regression_dir="$here/../fuzz_$1/regressions"
  else
    bin="$build/tests/fuzz/fuzz_$1" corpus="$here/corpus/$1" regression_dir="$here/regressions/$1"
  fi
}

for t in "${targets[@]}"; do
  locate "$t"
  [[ -x "$bin" ]] || { echo "missing fuzz target $bin (build the 'fuzz' preset)" >&2; exit 2; }
done

# One target: its regressions once, then fuzzing. Everything it prints goes to $work/$t.out; it
# passes only by leaving $work/$t.pass, so a target killed or crashing in any way counts as failed.
run_target() {
  local t=$1 art="$work/artifacts/$1" log dict=() regressions
  locate "$t"
  mkdir -p "$art" "$work/corpus/$t"
  [[ -f "$here/dict/$t.dict" ]] && dict=(-dict="$here/dict/$t.dict")
  regressions=("$regression_dir"/*)
  if [[ -e "${regressions[0]}" ]]; then
    log="$work/$t.regressions.log"
    echo "== $t: ${#regressions[@]} regression input(s)"
    if ! "$bin" "${limits[@]}" -artifact_prefix="$art/" "${regressions[@]}" >"$log" 2>&1; then
      report "$t (regressions)" "$log" "$art"
      return 0
    fi
  fi
  cp "$corpus"/* "$work/corpus/$t/"
  log="$work/$t.log"
  echo "== $t: fuzzing ${seconds} s"
  # shellcheck disable=SC2086
  if ! "$bin" "${limits[@]}" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$art/" ${SPG_FUZZ_ARGS:-} "$work/corpus/$t" >"$log" 2>&1; then
    report "$t" "$log" "$art"
    return 0
  fi
  grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$log" | tail -n 2 || true
  touch "$work/$t.pass"
}

report() {  # target, log, artifact dir
  echo "FUZZ FAILURE: $1 (log: $2)"
  tail -n 60 "$2"
  local found=0
  for a in "$3"/*; do
    [[ -e "$a" ]] || continue
    echo "REPRODUCER: $a   (run: $bin $a)"
    found=1
  done
  [[ $found -eq 1 ]] || echo "REPRODUCER: none written, see the log above"
}

# Each target is one libFuzzer process on one core: SPG_FUZZ_JOBS of them at a time (default: the
# number of cores). Each one's output is printed whole when it ends, never interleaved.
jobs="${SPG_FUZZ_JOBS:-$(nproc)}"
[[ "$jobs" =~ ^[0-9]+$ && "$jobs" -ge 1 ]] || { echo "SPG_FUZZ_JOBS must be >= 1" >&2; exit 2; }
running=0
for t in "${targets[@]}"; do
  if [[ $running -ge $jobs ]]; then
    wait -n || true
    running=$((running - 1))
  fi
  (run_target "$t" >"$work/$t.out" 2>&1; cat "$work/$t.out") &
  running=$((running + 1))
done
wait
for t in "${targets[@]}"; do
  [[ -e "$work/$t.pass" ]] || failed+=("$t")
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "FUZZING FAILED: ${failed[*]} -- reproducers and logs kept in $work" >&2
  exit 1
fi
rm -rf "$work"
echo "fuzzing passed: ${targets[*]} (${seconds} s each)"
