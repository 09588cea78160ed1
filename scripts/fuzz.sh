#!/usr/bin/env bash
# Long fuzzing run (issue 8, hostile input): builds the libFuzzer targets of tests/fuzz with clang,
# ASan and UBSan in build-fuzz/ and runs each target for SECONDS_PER_TARGET (default 60), one
# after another on one core, starting from its checked-in corpus. Prints inputs tried (libFuzzer's
# executed units) and crashes per target, and writes bench/results/fuzz.md and fuzz.csv.
# Needs clang: ADCC_FUZZ_TOOLS=1 scripts/install-deps.sh. CTest replays the corpora with g++
# (Fuzz.*_replay); crashers found here go to tests/fuzz/corpus/<target>/crash-* after the fix.
#   usage: scripts/fuzz.sh [SECONDS_PER_TARGET]
set -euo pipefail
SECS="${1:-60}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$ROOT/build-fuzz"
TARGETS=(scene_file urdf bundle request)
declare -A MAX_LEN=([scene_file]=8192 [urdf]=8192 [bundle]=16384 [request]=4096)

mkdir -p "$BUILD"
# -O1 with assertions on (no NDEBUG): ADCC_ASSERT invariants count as crashes too.
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only" \
  -DCMAKE_C_FLAGS_FUZZ="-O1 -gline-tables-only" -DADCC_FUZZ=ON \
  -DADCC_BUILD_TESTS=OFF -DADCC_BUILD_BENCH=OFF -DADCC_BUILD_EXAMPLES=OFF \
  -DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache > "$BUILD/fuzz-configure.log" 2>&1 ||
  { tail -20 "$BUILD/fuzz-configure.log"; exit 1; }
CCACHE_BASEDIR="$(dirname "$ROOT")" cmake --build "$BUILD" -j2 --target "${TARGETS[@]/#/fuzz_}" > "$BUILD/fuzz-build.log" 2>&1 ||
  { tail -30 "$BUILD/fuzz-build.log"; exit 1; }

RESULTS="$ROOT/bench/results"
mkdir -p "$RESULTS"
CSV="$RESULTS/fuzz.csv"
echo "target,seconds,inputs_tried,inputs_per_s,seed_files,corpus_after,coverage_edges,crashes" > "$CSV"
total_inputs=0
total_crashes=0
for t in "${TARGETS[@]}"; do
  RUN="$BUILD/run/$t"
  rm -rf "$RUN"
  mkdir -p "$RUN/corpus" "$RUN/artifacts"
  seeds=$(find "$ROOT/tests/fuzz/corpus/$t" -type f | wc -l)
  # New inputs go to the scratch corpus (first folder), never into the checked-in one.
  # -jobs=1 -workers=1: one process at a time (the machine's cores are shared); its log is fuzz-0.log.
  (cd "$RUN" && "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$SECS" -max_len="${MAX_LEN[$t]}" -timeout=10 \
     -rss_limit_mb=2048 -jobs=1 -workers=1 -print_final_stats=1 -artifact_prefix="$RUN/artifacts/" \
     "$RUN/corpus" "$ROOT/tests/fuzz/corpus/$t" > "$RUN/driver.log" 2>&1) || true
  LOG="$RUN/fuzz-0.log"
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$LOG" | awk '{print $2}' | tail -1)
  if [ -z "$execs" ]; then  # stopped by a crash before the final stats: the last status line
    execs=$(grep -o '^#[0-9]*' "$LOG" | tr -d '#' | tail -1)
  fi
  execs=${execs:-0}
  cov=$(grep -o 'cov: [0-9]*' "$LOG" | awk '{print $2}' | tail -1)
  crashes=$(find "$RUN/artifacts" -type f | wc -l)
  after=$(find "$RUN/corpus" -type f | wc -l)
  rate=$(awk -v e="$execs" -v s="$SECS" 'BEGIN{printf "%.0f", e/s}')
  echo "$t,$SECS,$execs,$rate,$seeds,$((seeds + after)),${cov:-0},$crashes" >> "$CSV"
  printf 'fuzz %-10s %6ss  %10s inputs tried (%s/s)  cov %s  crashes %s\n' "$t" "$SECS" "$execs" "$rate" "${cov:-0}" "$crashes"
  [ "$crashes" -gt 0 ] && find "$RUN/artifacts" -type f -printf '  crasher: %p\n'
  total_inputs=$((total_inputs + execs))
  total_crashes=$((total_crashes + crashes))
done

{
  echo "# Fuzzing (libFuzzer + ASan + UBSan, clang $(clang --version | head -1 | grep -o '[0-9][0-9.]*' | head -1))"
  echo
  echo "\`scripts/fuzz.sh $SECS\`: each target ${SECS} s on one core, one after another, from its"
  echo "checked-in corpus (tests/fuzz/corpus/<target>/). Inputs tried = libFuzzer executed units."
  echo "A crash is any sanitizer report, uncaught exception, failed invariant (e.g. an error message"
  echo "that is not valid UTF-8, scene info that does not serialise as JSON), timeout (10 s) or OOM."
  echo
  echo "| target | seconds | inputs tried | inputs/s | seed files | corpus after | coverage (edges) | crashes |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  tail -n +2 "$CSV" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s |\n", $1,$2,$3,$4,$5,$6,$7,$8}'
  echo
  echo "Total: $total_inputs inputs tried, $total_crashes crashes."
} > "$RESULTS/fuzz.md"
echo "fuzz: $total_inputs inputs tried, $total_crashes crashes (bench/results/fuzz.md)"
