#!/usr/bin/env bash
# Long fuzzing run (issue 8, hostile input): builds the libFuzzer targets of tests/fuzz with clang,
# ASan and UBSan in build-fuzz/ and runs each target for SECONDS_PER_TARGET (default 60), one
# after another, starting from its checked-in corpus, JOBS libFuzzer processes at once per target
# (default 1: the machine's cores are shared). Prints inputs tried (libFuzzer's executed units,
# summed over the jobs) and crashes per target, and writes bench/results/fuzz.md and fuzz.csv.
# Needs clang: ADCC_FUZZ_TOOLS=1 scripts/install-deps.sh; uses ccache when it is installed.
# The known leak inside urdfdom's parseURDF is suppressed (tests/fuzz/lsan.supp) so that the
# urdf and bundle targets run their full time; each suppressed report is counted in fuzz.md.
# CTest replays the corpora with g++ (Fuzz.*_replay); crashers found here go to
# tests/fuzz/corpus/<target>/crash-* after the fix.
#   usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [JOBS]
#   long run (issue 19): nice -n 19 scripts/fuzz.sh 3600 2
set -euo pipefail
SECS="${1:-60}"
JOBS="${2:-1}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$ROOT/build-fuzz"
TARGETS=(scene_file urdf bundle request)
declare -A MAX_LEN=([scene_file]=8192 [urdf]=8192 [bundle]=16384 [request]=4096)

mkdir -p "$BUILD"
LAUNCHER=()
if command -v ccache > /dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# -O1 with assertions on (no NDEBUG): ADCC_ASSERT invariants count as crashes too.
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_FUZZ="-O1 -gline-tables-only" -DADCC_FUZZ=ON \
  -DADCC_BUILD_TESTS=OFF -DADCC_BUILD_BENCH=OFF -DADCC_BUILD_EXAMPLES=OFF \
  "${LAUNCHER[@]}" > "$BUILD/fuzz-configure.log" 2>&1 ||
  { tail -20 "$BUILD/fuzz-configure.log"; exit 1; }
CCACHE_BASEDIR="$(dirname "$ROOT")" cmake --build "$BUILD" -j2 --target "${TARGETS[@]/#/fuzz_}" > "$BUILD/fuzz-build.log" 2>&1 ||
  { tail -30 "$BUILD/fuzz-build.log"; exit 1; }

RESULTS="$ROOT/bench/results"
mkdir -p "$RESULTS"
CSV="$RESULTS/fuzz.csv"
echo "target,seconds,jobs,inputs_tried,inputs_per_s,seed_files,corpus_after,coverage_edges,crashes,suppressed_urdfdom_leaks" > "$CSV"
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=1"
total_inputs=0
total_crashes=0
for t in "${TARGETS[@]}"; do
  RUN="$BUILD/run/$t"
  rm -rf "$RUN"
  mkdir -p "$RUN/corpus" "$RUN/artifacts"
  seeds=$(find "$ROOT/tests/fuzz/corpus/$t" -type f | wc -l)
  # New inputs go to the scratch corpus (first folder), never into the checked-in one.
  # -jobs=J -workers=J: J processes at once sharing the scratch corpus; logs fuzz-0.log ...
  (cd "$RUN" && "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECS" -max_len="${MAX_LEN[$t]}" -timeout=10 \
     -rss_limit_mb=2048 -jobs="$JOBS" -workers="$JOBS" -print_final_stats=1 -artifact_prefix="$RUN/artifacts/" \
     "$RUN/corpus" "$ROOT/tests/fuzz/corpus/$t" > "$RUN/driver.log" 2>&1) || true
  execs=0
  cov=0
  leaks=0
  for LOG in "$RUN"/fuzz-*.log; do
    [ -f "$LOG" ] || continue
    e=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$LOG" | awk '{print $2}' | tail -1)
    if [ -z "$e" ]; then  # stopped by a crash before the final stats: the last status line
      e=$(grep -o '^#[0-9]*' "$LOG" | tr -d '#' | tail -1)
    fi
    execs=$((execs + ${e:-0}))
    c=$(grep -o 'cov: [0-9]*' "$LOG" | awk '{print $2}' | tail -1)
    [ "${c:-0}" -gt "$cov" ] && cov=${c:-0}
    # print_suppressions: "<count> <bytes> urdf::parseURDF" lines under "Suppressions used:"
    l=$(grep -A4 'Suppressions used:' "$LOG" | grep 'parseURDF' | awk '{s+=$1} END {print s+0}')
    leaks=$((leaks + ${l:-0}))
  done
  crashes=$(find "$RUN/artifacts" -type f | wc -l)
  after=$(find "$RUN/corpus" -type f | wc -l)
  rate=$(awk -v e="$execs" -v s="$SECS" 'BEGIN{printf "%.0f", e/s}')
  echo "$t,$SECS,$JOBS,$execs,$rate,$seeds,$((seeds + after)),${cov:-0},$crashes,$leaks" >> "$CSV"
  printf 'fuzz %-10s %6ss x%s  %10s inputs tried (%s/s)  cov %s  crashes %s  suppressed urdfdom leaks %s\n' \
    "$t" "$SECS" "$JOBS" "$execs" "$rate" "${cov:-0}" "$crashes" "$leaks"
  [ "$crashes" -gt 0 ] && find "$RUN/artifacts" -type f -printf '  crasher: %p\n'
  total_inputs=$((total_inputs + execs))
  total_crashes=$((total_crashes + crashes))
done

{
  echo "# Fuzzing (libFuzzer + ASan + UBSan, clang $(clang --version | head -1 | grep -o '[0-9][0-9.]*' | head -1))"
  echo
  echo "\`scripts/fuzz.sh $SECS $JOBS\`: each target ${SECS} s with $JOBS libFuzzer process(es) at once, one target"
  echo "after another, from its checked-in corpus (tests/fuzz/corpus/<target>/). Inputs tried = libFuzzer"
  echo "executed units, summed over the processes; inputs/s = inputs tried / seconds."
  echo "A crash is any sanitizer report, uncaught exception, failed invariant (e.g. an error message"
  echo "that is not valid UTF-8, scene info that does not serialise as JSON), timeout (10 s) or OOM."
  echo
  echo "| target | seconds | jobs | inputs tried | inputs/s | seed files | corpus after | coverage (edges) | crashes | suppressed urdfdom leaks |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
  tail -n +2 "$CSV" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1,$2,$3,$4,$5,$6,$7,$8,$9,$10}'
  echo
  echo "Total: $total_inputs inputs tried, $total_crashes crashes."
  echo
  echo "Suppressed: LeakSanitizer reports whose allocations are all inside urdfdom's urdf::parseURDF"
  echo "(tests/fuzz/lsan.supp; reproducer tests/fuzz/leaks/bundle-urdfdom-leak). urdfdom leaks them for"
  echo "some malformed URDFs; it is not adcc's memory. Any other leak still counts as a crash."
} > "$RESULTS/fuzz.md"
echo "fuzz: $total_inputs inputs tried, $total_crashes crashes (bench/results/fuzz.md)"
