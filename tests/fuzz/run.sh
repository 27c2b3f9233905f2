#!/usr/bin/env bash
# Bounded fuzzing: tests/fuzz/run.sh <build-dir> <seconds-per-target> [target ...]
# For each target (default: all): replays tests/fuzz/regressions/<target>/ once, then fuzzes for
# <seconds> from a temporary copy of tests/fuzz/corpus/<target>/ (the tree is never written).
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

fail() {  # target, log, artifact dir
  echo "FUZZ FAILURE: $1 (log: $2)" >&2
  tail -n 60 "$2" >&2
  local found=0
  for a in "$3"/*; do
    [[ -e "$a" ]] || continue
    echo "REPRODUCER: $a   (run: $bin $a)" >&2
    found=1
  done
  [[ $found -eq 1 ]] || echo "REPRODUCER: none written, see the log above" >&2
  failed+=("$1")
}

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
  art="$work/artifacts/$t"
  mkdir -p "$art" "$work/corpus/$t"
  dict=()
  [[ -f "$here/dict/$t.dict" ]] && dict=(-dict="$here/dict/$t.dict")

  regressions=("$regression_dir"/*)
  if [[ -e "${regressions[0]}" ]]; then
    log="$work/$t.regressions.log"
    echo "== $t: ${#regressions[@]} regression input(s)"
    if ! "$bin" "${limits[@]}" -artifact_prefix="$art/" "${regressions[@]}" >"$log" 2>&1; then
      fail "$t (regressions)" "$log" "$art"
      continue
    fi
  fi

  cp "$corpus"/* "$work/corpus/$t/"
  log="$work/$t.log"
  echo "== $t: fuzzing ${seconds} s"
  # shellcheck disable=SC2086
  if ! "$bin" "${limits[@]}" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 \
      -artifact_prefix="$art/" ${SPG_FUZZ_ARGS:-} "$work/corpus/$t" >"$log" 2>&1; then
    fail "$t" "$log" "$art"
    continue
  fi
  grep -E "^stat::number_of_executed_units|^#[0-9]+.*DONE" "$log" | tail -n 2 || true
done

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "FUZZING FAILED: ${failed[*]} -- reproducers and logs kept in $work" >&2
  exit 1
fi
rm -rf "$work"
echo "fuzzing passed: ${targets[*]} (${seconds} s each)"
