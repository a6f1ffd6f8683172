#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, docs/fuzzing.md) in build/fuzz with clang and runs each
# for SECONDS under `nice`, one after the other.
#
#   scripts/fuzz.sh [case|mesh_obj|mesh_stl|all] SECONDS [libFuzzer options...]
#
# Corpus:    fuzz/corpus/<target>/   (gitignored; grows across runs; seeded from assets/ and
#                                     tests/bad_inputs/ on every run)
# Findings:  fuzz/crashes/<target>/  (gitignored; crash-*, timeout-*, oom-*, leak-* files)
# Logs:      fuzz/logs/<target>-<UTC time>.log
# Environment: FUZZ_NICE (default 15), FUZZ_JOBS (build parallelism, default 2),
#              FUZZ_TIMEOUT (s per input before it counts as a hang, default 1),
#              FUZZ_RSS_MB (memory limit per process, default 2048),
#              FUZZ_KEEP_GOING=1 (run on after a finding: libFuzzer -fork=1 -ignore_crashes=1
#              -ignore_timeouts=1 -ignore_ooms=1; every finding is still written to crashes/).
# Reproduce a finding: build/fuzz/fuzz/fuzz_<target> fuzz/crashes/<target>/crash-...
# Exit code: 0 when no target found anything, 1 when one did, 2 on bad usage.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
usage() {
  echo "usage: scripts/fuzz.sh [case|mesh_obj|mesh_stl|all] SECONDS [libFuzzer options...]" >&2
  exit 2
}
(($# >= 2)) || usage
which=$1
seconds=$2
shift 2
[[ "$seconds" =~ ^[0-9]+$ ]] && ((seconds > 0)) || usage
case "$which" in
  all) targets=(case mesh_obj mesh_stl) ;;
  case | mesh_obj | mesh_stl) targets=("$which") ;;
  *) usage ;;
esac

nice_level=${FUZZ_NICE:-15}
build="$root/build/fuzz"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DICEDEM_BUILD_FUZZ=ON -DICEDEM_BUILD_TESTS=OFF -DICEDEM_BUILD_BENCH=OFF "${launcher[@]}"
fi
nice -n 10 cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target fuzz

# Seeds per target: files copied into the corpus (libFuzzer only reads whole directories).
seeds() {
  case "$1" in
    case) echo "$root"/assets/cases/*.toml "$root"/tests/bad_inputs/cases/*.toml ;;
    mesh_obj) echo "$root"/assets/hulls/*.obj "$root"/tests/bad_inputs/meshes/*.obj "$root"/fuzz/seeds/obj/* ;;
    mesh_stl) echo "$root"/assets/hulls/*.stl "$root"/tests/bad_inputs/meshes/*.stl "$root"/fuzz/seeds/stl/* ;;
  esac
}
max_len() {
  case "$1" in
    case) echo 16384 ;;
    *) echo 131072 ;;  # the largest seed hull is 76 kB
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/lsan.supp:print_suppressions=0}  # assimp#5946
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$root/fuzz/logs"
keep_going=()
if [[ "${FUZZ_KEEP_GOING:-0}" == 1 ]]; then
  keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
fi
found=0
for t in "${targets[@]}"; do
  corpus="$root/fuzz/corpus/$t"
  crashes="$root/fuzz/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  for s in $(seeds "$t"); do cp -n "$s" "$corpus/seed-$(basename "$s")"; done
  log="$root/fuzz/logs/$t-$(date -u +%Y%m%dT%H%M%SZ).log"
  echo "fuzz.sh: $t for $seconds s (nice $nice_level); log $log"
  before=$(find "$crashes" -type f | wc -l)
  # -timeout: an input taking longer is a hang (every bad input is refused within 1 s:
  # README.md#bad-inputs).
  rc=0
  nice -n "$nice_level" "$build/fuzz/fuzz_$t" "$corpus" \
    -dict="$root/fuzz/dict/${t#mesh_}.dict" -artifact_prefix="$crashes/" \
    -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-1}" -rss_limit_mb="${FUZZ_RSS_MB:-2048}" \
    -max_len="$(max_len "$t")" -print_final_stats=1 "${keep_going[@]}" "$@" >"$log" 2>&1 || rc=$?
  after=$(find "$crashes" -type f | wc -l)
  grep -E "^(stat::|Done|INFO: Seed)|ERROR:|SUMMARY:" "$log" | tail -n 12 || true
  grep -E "^#[0-9]+:" "$log" | tail -n 1 || true  # -fork: the last status line (runs, coverage)
  if ((rc != 0 || after > before)); then
    echo "fuzz.sh: $t FOUND a problem (exit $rc); see $log and $crashes" >&2
    found=1
  else
    echo "fuzz.sh: $t: nothing found in $seconds s; corpus $(find "$corpus" -type f | wc -l) files"
  fi
done
exit "$found"
