#!/usr/bin/env bash
# Long fuzzing run (issue 8, hostile input): builds the libFuzzer targets of tests/fuzz with clang,
# ASan and UBSan in build-fuzz/ and runs each target, one after another, starting from its
# checked-in corpus, JOBS libFuzzer processes at once per target (default 1: the machine's cores
# are shared). Prints inputs tried (libFuzzer's executed units, summed over the jobs) and crashes
# per target, and writes bench/results/fuzz.md and fuzz.csv. A run of a subset of the targets
# (ADCC_FUZZ_TARGETS) replaces those targets' rows and keeps the others' from the last run of
# each (every row says when it finished and at which commit), so a long campaign can be run one
# target per sitting; bench/results/fuzz_notes.md, when present, is appended to fuzz.md.
# Two ways to stop a target:
#   by time:   SECONDS_PER_TARGET (default 60) of wall time;
#   by inputs: --runs N: N inputs per target, split over P processes of at most
#              ADCC_FUZZ_PROCESS_RUNS (default 250,000) inputs each, JOBS at a time (each
#              -runs=ceil(N/P), so the sum reaches N); SECONDS_PER_TARGET is then a time cap
#              (default 0: none), shared equally by the rounds of JOBS processes.
#              Why processes are capped: libFuzzer turns its per-input leak check off for good
#              after 1,000 checks in one process (each input whose mallocs and frees differ,
#              which the suppressed library leaks below keep causing); a process that did is
#              counted in the table (leak_check_off), and a leak it reports only at exit counts
#              as a crash.
# ADCC_FUZZ_UNTIL=EPOCH_SECONDS (e.g. $(date -d 04:20 +%s)) caps every target further at an equal
# share of the time left before then, so a long run ends by a deadline; a target stopped by it
# shows fewer inputs than asked (the table gives what each reached). ADCC_FUZZ_TARGETS="urdf bundle"
# runs a subset. ADCC_FUZZ_TIMEOUT (default 10) is libFuzzer's -timeout in wall seconds: raise it
# when the run is niced on a loaded machine, where a starved process can exceed it on any input.
# Needs clang: ADCC_FUZZ_TOOLS=1 scripts/install-deps.sh; uses ccache when it is installed.
# The known leaks inside urdfdom's parseURDF and inside libassimp are suppressed (tests/fuzz/lsan.supp)
# so that the urdf and bundle targets run their full time; what they leaked is counted in fuzz.md.
# CTest replays the corpora with g++ (Fuzz.*_replay); crashers found here go to
# tests/fuzz/corpus/<target>/crash-* after the fix.
#   usage: scripts/fuzz.sh [--runs N] [SECONDS_PER_TARGET] [JOBS]
#   long run (issue 19): nice -n 19 scripts/fuzz.sh --runs 1000000 0 2
set -euo pipefail
RUNS=0
if [ "${1:-}" = "--runs" ]; then
  RUNS="${2:?--runs needs a number of inputs}"
  shift 2
fi
if [ "$RUNS" -gt 0 ]; then SECS="${1:-0}"; else SECS="${1:-60}"; fi
JOBS="${2:-1}"
UNTIL="${ADCC_FUZZ_UNTIL:-0}"
TIMEOUT="${ADCC_FUZZ_TIMEOUT:-10}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD="$ROOT/build-fuzz"
ALL_TARGETS="scene_file urdf bundle request"  # also the row order of fuzz.csv
read -r -a TARGETS <<< "${ADCC_FUZZ_TARGETS:-$ALL_TARGETS}"
declare -A MAX_LEN=([scene_file]=8192 [urdf]=8192 [bundle]=16384 [request]=4096)

# The code fuzzed is what the build below compiles: recorded before it, so an edit made while
# it runs cannot mark the row (it did: 2026-12-22's bundle row, an edit to server/ during the build).
COMMIT="$(git -C "$ROOT" rev-parse --short HEAD 2> /dev/null || echo unknown)"
git -C "$ROOT" diff --quiet HEAD -- common server client idl tests/fuzz 2> /dev/null || COMMIT="$COMMIT+changes"
mkdir -p "$BUILD"
LAUNCHER=()
if command -v ccache > /dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# Assertions on (no NDEBUG): ADCC_ASSERT invariants count as crashes too. -O2 rather than
# libFuzzer's usual -O1: Eigen needs the inlining, and the corpus of a scene_file run replays in
# 78 s instead of 101 s (issue 19); ASan and UBSan check the same code either way.
OPT="-O2 -gline-tables-only"
CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="$OPT" \
  -DCMAKE_C_FLAGS_FUZZ="$OPT" -DADCC_FUZZ=ON \
  -DADCC_BUILD_TESTS=OFF -DADCC_BUILD_BENCH=OFF -DADCC_BUILD_EXAMPLES=OFF \
  "${LAUNCHER[@]}" > "$BUILD/fuzz-configure.log" 2>&1 ||
  { tail -20 "$BUILD/fuzz-configure.log"; exit 1; }
CCACHE_BASEDIR="$(dirname "$ROOT")" cmake --build "$BUILD" -j2 --target "${TARGETS[@]/#/fuzz_}" > "$BUILD/fuzz-build.log" 2>&1 ||
  { tail -30 "$BUILD/fuzz-build.log"; exit 1; }

RESULTS="$ROOT/bench/results"
mkdir -p "$RESULTS"
CSV="$RESULTS/fuzz.csv"
HEADER="target,seconds,jobs,runs_asked,inputs_tried,inputs_per_s,seed_files,corpus_after,coverage_edges,crashes,urdfdom_leaked_objects,urdfdom_leaked_bytes,assimp_leaked_objects,assimp_leaked_bytes,slow_units,leak_check_off,finished_utc,commit"
# The header before 2026-12-22, whose rows are carried over: its leak counts summed every cumulative
# LeakSanitizer summary (see suppressed() below), so a nonzero one reads n/a; it did not look for
# processes that turned the leak check off (n/a).
OLD_HEADER="target,seconds,jobs,runs_asked,inputs_tried,inputs_per_s,seed_files,corpus_after,coverage_edges,crashes,suppressed_urdfdom_leaks,suppressed_assimp_leaks,slow_units,finished_utc,commit"
PROCESS_RUNS="${ADCC_FUZZ_PROCESS_RUNS:-250000}"
STARTED="$(date -u +%Y-%m-%dT%H:%MZ)"
NEW="$(mktemp)"
trap 'rm -f "$NEW"' EXIT
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=1"
# What a process leaked inside one suppressed library: "<objects> <bytes>". LeakSanitizer's
# "Suppressions used:" summary is cumulative over the process and printed again at every leak
# check (libFuzzer checks after each input whose mallocs and frees differ), so only a log's last
# summary counts: summing every summary counted one leak hundreds of times (rows before
# 2026-12-22 did). It is a lower bound: once an allocation stack is suppressed, LeakSanitizer
# ignores later leaks from the same stack, so each distinct leaking stack counts once.
suppressed() {
  grep -A4 'Suppressions used:' "$1" | grep -F "$2" | tail -1 | awk '{print $1 + 0, $2 + 0}' || true
}
total_inputs=0
total_crashes=0
left=${#TARGETS[@]}
for t in "${TARGETS[@]}"; do
  # This target's time cap (0: none): SECONDS_PER_TARGET, and its share of the time to UNTIL.
  cap="$SECS"
  if [ "$UNTIL" -gt 0 ]; then
    share=$(( (UNTIL - $(date +%s)) / left ))
    [ "$share" -lt 1 ] && share=1
    if [ "$cap" -eq 0 ] || [ "$share" -lt "$cap" ]; then cap="$share"; fi
  fi
  left=$((left - 1))
  procs="$JOBS"
  if [ "$RUNS" -gt 0 ]; then
    procs=$(( (RUNS + PROCESS_RUNS - 1) / PROCESS_RUNS ))
    procs=$(( (procs + JOBS - 1) / JOBS * JOBS ))  # whole rounds of JOBS processes
  fi
  rounds=$((procs / JOBS))
  STOP=(-max_total_time="$(( cap > 0 ? (cap + rounds - 1) / rounds : 0 ))")
  [ "$RUNS" -gt 0 ] && STOP+=(-runs=$(( (RUNS + procs - 1) / procs )))
  RUN="$BUILD/run/$t"
  rm -rf "$RUN"
  mkdir -p "$RUN/corpus" "$RUN/artifacts"
  seeds=$(find "$ROOT/tests/fuzz/corpus/$t" -type f | wc -l)
  # New inputs go to the scratch corpus (first folder), never into the checked-in one.
  # -jobs=P -workers=J: P processes, J at once, sharing the scratch corpus; logs fuzz-0.log ...
  t0=$(date +%s.%N)
  (cd "$RUN" && "$BUILD/tests/fuzz/fuzz_$t" "${STOP[@]}" -max_len="${MAX_LEN[$t]}" -timeout="$TIMEOUT" \
     -rss_limit_mb=2048 -jobs="$procs" -workers="$JOBS" -print_final_stats=1 -artifact_prefix="$RUN/artifacts/" \
     "$RUN/corpus" "$ROOT/tests/fuzz/corpus/$t" > "$RUN/driver.log" 2>&1) || true
  took=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN{printf "%.0f", b-a}')
  execs=0
  cov=0
  u_objects=0 u_bytes=0 a_objects=0 a_bytes=0
  for LOG in "$RUN"/fuzz-*.log; do
    [ -f "$LOG" ] || continue
    e=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$LOG" | awk '{print $2}' | tail -1 || true)
    if [ -z "$e" ]; then  # stopped by a crash before the final stats: the last status line
      e=$(grep -o '^#[0-9]*' "$LOG" | tr -d '#' | tail -1 || true)
    fi
    execs=$((execs + ${e:-0}))
    c=$(grep -o 'cov: [0-9]*' "$LOG" | awk '{print $2}' | tail -1 || true)
    [ "${c:-0}" -gt "$cov" ] && cov=${c:-0}
    read -r o b <<< "$(suppressed "$LOG" urdf::parseURDF)"
    u_objects=$((u_objects + ${o:-0})) u_bytes=$((u_bytes + ${b:-0}))
    read -r o b <<< "$(suppressed "$LOG" libassimp.so.5)"
    a_objects=$((a_objects + ${o:-0})) a_bytes=$((a_bytes + ${b:-0}))
  done
  # Findings: crash-, leak-, timeout-, oom- files. slow-unit- files only record an input that
  # took >= 10 s of wall time (-report_slow_units) and finished (counted apart; replay it to judge).
  crashes=$(find "$RUN/artifacts" -type f ! -name 'slow-unit-*' | wc -l)
  # A leak found at a process's exit (after its per-input check was turned off) writes no file:
  # each leak report beyond the leak-* files is a crash too.
  leak_reports=$(cat "$RUN"/fuzz-*.log 2> /dev/null | grep -c 'ERROR: LeakSanitizer: detected memory leaks' || true)
  leak_files=$(find "$RUN/artifacts" -type f -name 'leak-*' | wc -l)
  [ "${leak_reports:-0}" -gt "$leak_files" ] && crashes=$((crashes + leak_reports - leak_files))
  off=$(grep -l 'disabled leak detection' "$RUN"/fuzz-*.log 2> /dev/null | wc -l || true)
  slow=$(find "$RUN/artifacts" -type f -name 'slow-unit-*' | wc -l)
  after=$(find "$RUN/corpus" -type f | wc -l)
  rate=$(awk -v e="$execs" -v s="$took" 'BEGIN{printf "%.0f", (s > 0 ? e / s : 0)}')
  echo "$t,$took,$JOBS,$RUNS,$execs,$rate,$seeds,$((seeds + after)),${cov:-0},$crashes,$u_objects,$u_bytes,$a_objects,$a_bytes,$slow,$off,$(date -u +%Y-%m-%dT%H:%MZ),$COMMIT" >> "$NEW"
  printf 'fuzz %-10s %6ss x%s  %10s inputs tried (%s/s)  cov %s  crashes %s  leaked (suppressed): urdfdom %s objects %s B, assimp %s objects %s B  slow units %s  leak check off in %s of %s processes\n' \
    "$t" "$took" "$JOBS" "$execs" "$rate" "${cov:-0}" "$crashes" "$u_objects" "$u_bytes" "$a_objects" "$a_bytes" "$slow" "$off" "$procs"
  [ "$crashes" -gt 0 ] && find "$RUN/artifacts" -type f ! -name 'slow-unit-*' -printf '  crasher: %p\n'
  total_inputs=$((total_inputs + execs))
  total_crashes=$((total_crashes + crashes))
done

# Rows of the targets not run now stay as their last run left them (same columns only).
{
  echo "$HEADER"
  for t in $ALL_TARGETS; do
    if grep -q "^$t," "$NEW"; then
      grep "^$t," "$NEW"
    elif [ -f "$CSV" ] && [ "$(head -1 "$CSV")" = "$HEADER" ]; then
      grep "^$t," "$CSV" || true
    elif [ -f "$CSV" ] && [ "$(head -1 "$CSV")" = "$OLD_HEADER" ]; then
      grep "^$t," "$CSV" | awk -F, -v OFS=, '{n = ($11 == 0 ? "0,0" : "n/a,n/a"); a = ($12 == 0 ? "0,0" : "n/a,n/a");
        print $1,$2,$3,$4,$5,$6,$7,$8,$9,$10,n,a,$13,"n/a",$14,$15}' || true
    fi
  done
} > "$CSV.tmp"
mv "$CSV.tmp" "$CSV"
all_inputs=$(tail -n +2 "$CSV" | awk -F, '{s+=$5} END {print s+0}')
all_crashes=$(tail -n +2 "$CSV" | awk -F, '{s+=$10} END {print s+0}')

{
  echo "# Fuzzing (libFuzzer + ASan + UBSan, $OPT, clang $(clang --version | head -1 | grep -o '[0-9][0-9.]*' | head -1))"
  echo
  if [ "$RUNS" -gt 0 ]; then
    echo "\`scripts/fuzz.sh --runs $RUNS $SECS $JOBS\`: each target until $RUNS inputs, over $procs libFuzzer processes"
    echo "($JOBS at a time, each -runs=$(( (RUNS + procs - 1) / procs ))), time cap per target ${SECS} s (0: none)$([ "$UNTIL" -gt 0 ] && echo ", all done by $(date -u -d @"$UNTIL" +%H:%M) UTC"),"
  else
    echo "\`scripts/fuzz.sh $SECS $JOBS\`: each target ${SECS} s with $JOBS libFuzzer process(es) at once,"
  fi
  echo "one target after another, from its checked-in corpus (tests/fuzz/corpus/<target>/). Inputs tried ="
  echo "libFuzzer executed units, summed over the processes; seconds = wall time the target took;"
  echo "inputs/s = inputs tried / seconds. Machine: $(nproc) cores; load average at the end $(cut -d' ' -f1-3 /proc/loadavg)."
  echo "A crash is any sanitizer report, uncaught exception, failed invariant (e.g. an error message"
  echo "that is not valid UTF-8, scene info that does not serialise as JSON), timeout ($TIMEOUT s) or OOM."
  echo "Slow units: inputs that took >= 10 s of wall time yet finished (libFuzzer's -report_slow_units, slow-unit-* files): not"
  echo "findings by themselves; a niced run on a loaded machine records scheduling stalls this way."
  echo
  echo "The command above (started $STARTED) made the rows of: ${TARGETS[*]}. Any other row is the last run of that target,"
  echo "by the same script with ADCC_FUZZ_TARGETS naming it (see the notes below). Commit: the code fuzzed (+changes: uncommitted edits)."
  echo
  echo "| target | seconds | jobs | inputs asked | inputs tried | inputs/s | seed files | corpus after | coverage (edges) | crashes | urdfdom leaked (suppressed) | assimp leaked (suppressed) | slow units | leak check off (processes) | finished (UTC) | commit |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|"
  tail -n +2 "$CSV" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1,$2,$3,($4>0?$4:"-"),$5,$6,$7,$8,$9,$10,
    ($11=="n/a"?"n/a":$11" objects, "$12" B"),($13=="n/a"?"n/a":$13" objects, "$14" B"),$15,$16,$17,$18}'
  echo
  echo "This run: $total_inputs inputs tried, $total_crashes crashes. All rows: $all_inputs inputs tried, $all_crashes crashes."
  echo
  echo "Suppressed (tests/fuzz/lsan.supp), and counted above as the objects and bytes they leaked (summed over"
  echo "the processes; n/a: not counted by that row's run, see the notes): LeakSanitizer reports whose allocation"
  echo "stack passes through urdfdom's urdf::parseURDF (reproducer tests/fuzz/leaks/bundle-urdfdom-leak) or"
  echo "through libassimp.so.5 (its OBJ importer: reproducer tests/fuzz/leaks/bundle-assimp-obj-leak, upstream"
  echo "assimp/assimp#4131). Both libraries leak for some malformed inputs; it is not adcc's memory and"
  echo "adcc cannot free it. Any other leak still counts as a crash, found after an input or at a process's exit."
  echo "The counts are lower bounds: LeakSanitizer counts each distinct leaking allocation stack once per process."
  echo "Leak check off: processes in which libFuzzer turned its per-input leak check off (after 1,000 checks);"
  echo "LeakSanitizer still checks them at exit, and a leak found then counts as a crash."
  if [ -f "$RESULTS/fuzz_notes.md" ]; then
    echo
    cat "$RESULTS/fuzz_notes.md"
  fi
} > "$RESULTS/fuzz.md"
echo "fuzz: $total_inputs inputs tried, $total_crashes crashes (bench/results/fuzz.md)"
