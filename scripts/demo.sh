#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job: the adccd daemon
# on loopback (127.0.0.1, DDS domain $ADCC_DEMO_DOMAIN, default 42) with the builtin demo scene,
# then client batches against it through `adcc submit`, checked against the same batch in
# process, then a clean shutdown of the daemon.
# With ADCC_BIN and ADCCD_BIN set (the paths of installed adcc and adccd, as in the image of
# docker/Dockerfile) nothing is installed or built; its files then go to $ADCC_DEMO_DIR.
set -euo pipefail
if [ -n "${ADCC_BIN:-}" ] && [ -n "${ADCCD_BIN:-}" ]; then
  ADCC=$ADCC_BIN
  ADCCD=$ADCCD_BIN
  OUT=${ADCC_DEMO_DIR:-${TMPDIR:-/tmp}/adcc-demo}
else
  cd "$(dirname "$0")/.."
  scripts/install-deps.sh
  # The quick start builds the product only: no tests, no benchmarks (scripts/test.sh builds both).
  scripts/build.sh -DADCC_BUILD_TESTS=OFF -DADCC_BENCH=OFF > build.log 2>&1 || { tail -40 build.log >&2; echo "build failed (build.log)" >&2; exit 1; }
  ADCC=build/cli/adcc
  ADCCD=build/server/adccd
  OUT=build
fi
mkdir -p "$OUT"
DOMAIN=${ADCC_DEMO_DOMAIN:-42}
PREFIX=adccdemo
LOG=$OUT/adccd-demo.log

echo
echo "== adccd --domain $DOMAIN --preload builtin:demo   (loopback only; log: $LOG)"
$ADCCD --domain "$DOMAIN" --threads 2 --preload builtin:demo --shm-prefix "$PREFIX" 2> "$LOG" &
DAEMON=$!
stop_daemon() {
  if kill -0 "$DAEMON" 2> /dev/null; then
    kill -TERM "$DAEMON"
    wait "$DAEMON" || true
  fi
  $ADCC scenes list --prefix "$PREFIX" --json | python3 -c 'import json,sys; [print(s["scene_id"]) for s in json.load(sys.stdin)["segments"] if s.get("scene_id")]' |
    while read -r id; do $ADCC scenes remove --prefix "$PREFIX" "$id" > /dev/null; done
}
trap stop_daemon EXIT

echo
echo "== adcc status"
$ADCC status --domain "$DOMAIN" --connect-timeout 20

echo
echo "== adcc submit: 16 random motions of the demo arm, certified by the daemon (refined, the default; epsilon 1e-3)"
$ADCC submit --scene builtin:demo --random 16 --seed 7 --domain "$DOMAIN"

echo
echo "== adcc submit: 6 colliding motions: the pair, where, and the certified-free prefix"
$ADCC submit --scene builtin:demo --random 6 --seed 7 --colliding --free-prefix --domain "$DOMAIN"

echo
echo "== the same 200-motion batch through the daemon and in process: same verdicts?"
$ADCC submit --scene builtin:demo --random 200 --seed 11 --free-prefix --domain "$DOMAIN" --json > "$OUT/demo-remote.jsonl"
$ADCC check --scene builtin:demo --random 200 --seed 11 --free-prefix --threads 2 --json > "$OUT/demo-local.jsonl"
python3 - "$OUT/demo-remote.jsonl" "$OUT/demo-local.jsonl" <<'PY'
import json, sys
remote = [json.loads(l) for l in open(sys.argv[1])]
local = [json.loads(l) for l in open(sys.argv[2])]
# The verdicts must agree. The daemon may share a long segment between its workers, and then a
# colliding one may name another contact (docs/checker.md#threads), so witnesses are only counted.
same = sum(a["verdict"] == b["verdict"] for a, b in zip(remote, local))
witness = lambda r: (r.get("witness", {}).get("t"), r.get("free_prefix"))
same_witness = sum(witness(a) == witness(b) for a, b in zip(remote, local))
verdicts = {v: sum(r["verdict"] == v for r in remote) for v in ("free", "colliding", "undecided", "invalid")}
print(f"{len(remote)} motions: {verdicts}; verdicts identical to in-process: {same}/{len(local)} "
      f"(witness and free prefix too: {same_witness})")
sys.exit(0 if same == len(local) == len(remote) else 1)
PY

echo
echo "== adcc submit again: the daemon's partial-queue cache answers what it has seen"
$ADCC submit --scene builtin:demo --random 200 --seed 11 --free-prefix --domain "$DOMAIN" --json |
  python3 -c 'import json,sys; r=[json.loads(l) for l in sys.stdin]; h=sum(x["stats"]["cache_hits"] for x in r); print(len(r), "motions,", h, "answered from the cache")'

echo
echo "== adcc status; then SIGTERM: the daemon answers what is in flight and stops"
$ADCC status --domain "$DOMAIN"
stop_daemon
trap - EXIT
tail -n 2 "$LOG"
