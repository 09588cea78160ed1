#!/usr/bin/env bash
# The deployment, tested: builds the image of docker/Dockerfile with whichever container engine
# works here (docker, else podman; podman, podman-compose and runc are installed from Debian when
# neither is present and apt-get is), runs the image's demo, then docker/compose.yaml (a daemon,
# two replicas, a load client), checks their output, and removes every image, container, volume
# and network it made. Prints the image size, the build time and the daemon's start-up time.
#   scripts/container-test.sh           # ~15 min on 2 cores for a first build, ~1 min with layers
# Environment: ADCC_BASE (base image, default debian:bookworm-slim; made with debootstrap when it
# can be neither found nor pulled, the root file system kept in /var/tmp for the next run),
# ADCC_TESTS=1 (run the GoogleTest suite in the build stage), ADCC_KEEP_IMAGE=1 (keep the image).
# Exit status 77 (and a line saying so) when no container engine works: skipped, not failed.
# CI (scripts/test.sh) runs this only with ADCC_CONTAINER_TEST=1.
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${ADCC_BASE:-debian:bookworm-slim}
TAG=localhost/adcc:container-test
PROJECT=adcc-ct$$
WORK=$(mktemp -d /tmp/adcc-container-test.XXXXXX)
say() { echo "container-test: $*"; }
fail() {
  echo "container-test: FAILED: $*" >&2
  exit 1
}

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
install_podman() {
  command -v apt-get > /dev/null || return 1
  say "installing podman, runc, podman-compose, the dnsname CNI plugin and debootstrap (Debian)"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends podman runc podman-compose \
    golang-github-containernetworking-plugin-dnsname debootstrap > "$WORK/apt.log" 2>&1 || {
    tail -20 "$WORK/apt.log" >&2
    return 1
  }
}

# --- the engine ------------------------------------------------------------------------------
ENGINE=""
if command -v docker > /dev/null && docker info > /dev/null 2>&1; then
  ENGINE=docker
elif command -v podman > /dev/null || install_podman; then
  ENGINE=podman
fi
if [ -z "$ENGINE" ] || ! "$ENGINE" info > /dev/null 2>&1; then
  echo "container-test: SKIPPED: no working container engine (neither docker nor podman runs here, nor can podman be installed)"
  exit 77
fi
ENGINE_FLAGS=()
BUILD_FLAGS=()
RUN_FLAGS=()
if [ "$ENGINE" = podman ]; then
  # DEPENDENCIES.md ("Containers"): crun fails on a hybrid cgroup layout and on raising
  # RLIMIT_NOFILE/NPROC; runc with explicit limits works on both.
  command -v runc > /dev/null && ENGINE_FLAGS=(--runtime runc)
  BUILD_FLAGS=(--ulimit nofile=20000:20000 --ulimit nproc=32768:32768)
  RUN_FLAGS=("${BUILD_FLAGS[@]}")
fi
engine() { "$ENGINE" "${ENGINE_FLAGS[@]}" "$@"; }
if [ "$ENGINE" = docker ]; then
  if docker compose version > /dev/null 2>&1; then COMPOSE=(docker compose); else COMPOSE=(docker-compose); fi
else
  if ! command -v podman-compose > /dev/null || ! command -v runc > /dev/null || [ ! -e /usr/lib/cni/dnsname ]; then
    install_podman || fail "podman-compose, runc or the dnsname CNI plugin missing and not installable"
    command -v runc > /dev/null && ENGINE_FLAGS=(--runtime runc)
  fi
  # podman-compose passes --podman-args to every podman call: the runtime choice goes there.
  COMPOSE=(podman-compose --podman-run-args "${RUN_FLAGS[*]}")
  [ ${#ENGINE_FLAGS[@]} -gt 0 ] && COMPOSE+=(--podman-args "${ENGINE_FLAGS[*]}")
  # Service names resolve through the dnsname plugin (DEPENDENCIES.md); discovery itself is
  # multicast (compose.yaml), the names are for people and for depends_on.
fi
say "engine: $ENGINE ($("$ENGINE" --version | head -1))"

MADE_BASE=0
cleanup() {
  set +e
  if [ -f "$WORK/compose-up" ]; then
    ADCC_IMAGE=$TAG "${COMPOSE[@]}" -p "$PROJECT" -f docker/compose.yaml down > "$WORK/down.log" 2>&1
    for c in $(engine ps -aq --filter "label=com.docker.compose.project=$PROJECT"); do engine rm -f "$c" > /dev/null; done
    for n in $(engine network ls -q --filter "label=com.docker.compose.project=$PROJECT") \
      $(engine network ls --format '{{.Name}}' | grep "^${PROJECT}_default$\|^${PROJECT}-default$\|^${PROJECT}_default_net$"); do
      engine network rm -f "$n" > /dev/null
    done
    engine volume rm -f "${PROJECT}_scenes" > /dev/null 2>&1
  fi
  engine rm -f "$PROJECT-demo" "$PROJECT-daemon" > /dev/null 2>&1
  if [ "${ADCC_KEEP_IMAGE:-0}" != 1 ]; then
    engine rmi -f "$TAG" "$TAG-build" > /dev/null 2>&1
  fi
  [ "$MADE_BASE" = 1 ] && engine rmi -f "$BASE" > /dev/null 2>&1
  rm -rf "$WORK"
}
trap cleanup EXIT

# --- the base image --------------------------------------------------------------------------
if ! engine image exists "$BASE" > /dev/null 2>&1 && ! engine image inspect "$BASE" > /dev/null 2>&1; then
  if timeout 120 "$ENGINE" "${ENGINE_FLAGS[@]}" pull -q "$BASE" > /dev/null 2>&1; then
    say "pulled $BASE"
  else
    # No registry (the reference machines): Debian 12 minbase by debootstrap, slimmed like
    # Debian's own -slim images (no apt lists, documentation, manuals or translations).
    ROOTFS=${ADCC_BASE_ROOTFS:-/var/tmp/adcc-bookworm-rootfs}
    if [ ! -x "$ROOTFS/bin/sh" ]; then
      command -v debootstrap > /dev/null || $SUDO apt-get install -y -qq debootstrap > /dev/null
      say "making $BASE with debootstrap in $ROOTFS (kept for the next run)"
      $SUDO debootstrap --variant=minbase bookworm "$ROOTFS" http://deb.debian.org/debian > "$WORK/debootstrap.log" 2>&1 ||
        { tail -20 "$WORK/debootstrap.log" >&2; fail "debootstrap"; }
      $SUDO rm -rf "$ROOTFS"/var/lib/apt/lists/* "$ROOTFS"/var/cache/apt/* "$ROOTFS"/usr/share/doc/* \
        "$ROOTFS"/usr/share/man/* "$ROOTFS"/usr/share/info/* "$ROOTFS"/usr/share/locale/* "$ROOTFS"/var/log/*
      printf '%s\n' 'path-exclude /usr/share/doc/*' 'path-include /usr/share/doc/*/copyright' \
        'path-exclude /usr/share/man/*' 'path-exclude /usr/share/info/*' 'path-exclude /usr/share/locale/*' |
        $SUDO tee "$ROOTFS/etc/dpkg/dpkg.cfg.d/slim" > /dev/null
    fi
    $SUDO tar -C "$ROOTFS" -c . | engine import - "$BASE" > /dev/null
    MADE_BASE=1
    say "imported $BASE from $ROOTFS"
  fi
fi

# --- build -----------------------------------------------------------------------------------
say "building $TAG (log: $WORK/build.log)"
t0=$(date +%s)
# The build stage is tagged too, so that cleaning up removes its layers with it.
for target in build final; do
  args=(-f docker/Dockerfile --build-arg "BASE=$BASE" --build-arg "ADCC_TESTS=${ADCC_TESTS:-0}")
  if [ "$target" = build ]; then args+=(--target build -t "$TAG-build"); else args+=(-t "$TAG"); fi
  nice -n 10 "$ENGINE" "${ENGINE_FLAGS[@]}" build "${BUILD_FLAGS[@]}" "${args[@]}" . >> "$WORK/build.log" 2>&1 ||
    { tail -40 "$WORK/build.log" >&2; fail "image build"; }
done
BUILD_S=$(($(date +%s) - t0))
SIZE=$(engine image inspect "$TAG" --format '{{.Size}}')
SIZE_MB=$((SIZE / 1000000))
say "image $TAG: $SIZE_MB MB, built in $BUILD_S s"
[ "$SIZE_MB" -le 300 ] || fail "the image is $SIZE_MB MB, over the 300 MB target"
USER_ID=$(engine run --rm "${RUN_FLAGS[@]}" "$TAG" id -u)
[ "$USER_ID" != 0 ] || fail "the image runs as root"

# --- the demo (docker run IMAGE) -------------------------------------------------------------
say "docker run IMAGE: the demo"
t0=$(date +%s)
engine run --rm --name "$PROJECT-demo" "${RUN_FLAGS[@]}" "$TAG" > "$WORK/demo.log" 2>&1 ||
  { cat "$WORK/demo.log" >&2; fail "the demo exited non-zero"; }
DEMO_S=$(($(date +%s) - t0))
sed 's/^/  | /' "$WORK/demo.log"
grep -q "identical to in-process: 200/200" "$WORK/demo.log" || fail "demo: remote and in-process verdicts differ"
grep -q "^200 motions, 200 answered from the cache" "$WORK/demo.log" || fail "demo: the second batch did not come from the cache"
# adcc status after the batches: nothing queued or in flight, all four requests done.
grep "^server " "$WORK/demo.log" | tail -1 | grep -q "0 queued / 0 running paths, 0 requests in flight, 4 done" ||
  fail "demo: the last adcc status is not the finished state"
grep -q "scripts/install-deps.sh\|adcc: installing\|Building CXX" "$WORK/demo.log" && fail "demo: it built at start"

# --- a daemon (docker run IMAGE adccd ...): start-up time to its first answer -----------------
t0=$(date +%s.%N)
engine run -d --name "$PROJECT-daemon" "${RUN_FLAGS[@]}" "$TAG" adccd --domain 7 --preload builtin:demo > /dev/null
engine exec "$PROJECT-daemon" adcc status --domain 7 --connect-timeout 30 > "$WORK/daemon-status.log" 2>&1 ||
  { cat "$WORK/daemon-status.log" >&2; engine logs "$PROJECT-daemon" >&2; fail "the daemon did not answer adcc status"; }
START_S=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
engine stop -t 10 "$PROJECT-daemon" > /dev/null
engine logs "$PROJECT-daemon" 2>&1 | grep -q '"event":"server_stopped"' || fail "the daemon did not stop cleanly on SIGTERM"
engine logs "$PROJECT-daemon" 2>&1 | grep -q '"compile_worker":"/usr/local/bin/adcc-compile-worker"' ||
  fail "the daemon in the image did not find its compile worker (uploads would compile unsandboxed)"
engine rm "$PROJECT-daemon" > /dev/null
say "daemon: run to its first adcc status answer in $START_S s (status waits up to 1 s for a current sample)"

# --- compose: a daemon, two replicas, a load client ------------------------------------------
say "compose (project $PROJECT)"
touch "$WORK/compose-up"
if [ "$ENGINE" = podman ]; then
  # podman-compose 1.0.3 ignores a volume's driver_opts: the scene volume is made as declared
  # (1 GiB as tmpfs blocks: podman takes size= for a quota). Podman gives a new volume the owner
  # and mode of the image's mount point at its first mount (root, 0755: no shm_open for uid
  # 10001), and ignores nocopy: one throwaway mount first, later mounts keep mode 1777.
  engine volume create --label "com.docker.compose.project=$PROJECT" --label "io.podman.compose.project=$PROJECT" \
    --opt type=tmpfs --opt device=tmpfs --opt o=mode=1777,nr_blocks=262144 "${PROJECT}_scenes" > /dev/null
  engine run --rm "${RUN_FLAGS[@]}" -v "${PROJECT}_scenes:/dev/shm" "$TAG" true > /dev/null 2>&1
fi
ADCC_IMAGE=$TAG "${COMPOSE[@]}" -p "$PROJECT" -f docker/compose.yaml up -d --no-build > "$WORK/up.log" 2>&1 ||
  { cat "$WORK/up.log" >&2; fail "compose up"; }
name_of() { engine ps -a --filter "label=com.docker.compose.project=$PROJECT" --format '{{.Names}}' | grep -E "[_-]$1[_-]1$" | head -1; }
LOAD=$(name_of load)
[ -n "$LOAD" ] || { cat "$WORK/up.log" >&2; fail "no load container"; }
LOAD_RC=$(timeout 600 "$ENGINE" "${ENGINE_FLAGS[@]}" wait "$LOAD" | tail -1) || fail "the load client did not finish within 600 s"
engine logs "$LOAD" > "$WORK/load.log" 2>&1
say "load client (exit $LOAD_RC): $(tail -1 "$WORK/load.log")"
[ "$LOAD_RC" = 0 ] || { cat "$WORK/load.log" >&2; fail "the load client failed"; }
# 2,000 answered, none undecided or invalid, spread over all three daemons.
summary=$(tail -1 "$WORK/load.log")
echo "$summary" | grep -qE "^2000 segments: [0-9]+ free, [0-9]+ colliding, 0 undecided, 0 invalid" || fail "load: $summary"
[ "$(echo "$summary" | sed -n 's/.*server \([^)]*\)).*/\1/p' | tr ',' '\n' | sort -u | grep -c .)" = 3 ] ||
  fail "load: not answered by all three daemons ($summary)"
# The same batch in process: the same verdicts.
local_summary=$(engine run --rm "${RUN_FLAGS[@]}" "$TAG" adcc check --scene builtin:fig11c --random 2000 --seed 1 --threads 2 | tail -1)
[ "$(echo "$summary" | cut -d'(' -f1)" = "$(echo "$local_summary" | cut -d'(' -f1)" ] ||
  fail "load: daemons and in process differ: '$summary' vs '$local_summary'"
# One segment in the shared /dev/shm, the scene every daemon serves.
SCENE=$(engine exec "$(name_of adccd)" adcc scenes list --json | python3 -c 'import json,sys; s=[x for x in json.load(sys.stdin)["segments"] if x["valid"]]; assert len(s)==1, s; print(s[0]["scene_id"])') ||
  fail "not exactly one valid scene segment in the shared /dev/shm"
paths_total=0
attached=()
for svc in adccd replica1 replica2; do
  c=$(name_of "$svc")
  [ -n "$c" ] || fail "no $svc container"
  # The health check as the engine runs it (podman without systemd runs it only when asked).
  if [ "$ENGINE" = podman ]; then
    engine healthcheck run "$c" > /dev/null || fail "$svc: health check failed"
  else
    [ "$(docker inspect -f '{{.State.Health.Status}}' "$c")" = healthy ] || fail "$svc: not healthy"
  fi
  # Its status, current: nothing queued or in flight, its share of the 2,000 done.
  st=$(engine exec "$c" adcc status --domain 42 --interface eth0 --json)
  read -r queued inflight paths current < <(echo "$st" | python3 -c 'import json,sys; s=json.load(sys.stdin)["servers"]; assert len(s)==1, s; s=s[0]; print(s["queued_paths"], s["requests_in_flight"], s["paths_done"], s["status_current"])')
  say "$svc: $paths paths done, $queued queued, $inflight requests in flight (status current: $current)"
  [ "$queued" = 0 ] && [ "$inflight" = 0 ] && [ "$current" = True ] && [ "$paths" -gt 0 ] || fail "$svc: status $st"
  paths_total=$((paths_total + paths))
  # It maps the one segment of the shared /dev/shm (attached at start, or compiled at the same
  # time as another daemon and the loser of O_EXCL attached the winner's: podman-compose 1.0.3
  # starts the replicas without waiting for adccd's health).
  engine exec "$c" grep -q "/dev/shm/adcc\.$SCENE" /proc/1/maps || fail "$svc: does not map the shared scene segment"
  engine logs "$c" 2>&1 | grep -q '"event":"scene_attached"' && attached+=("$svc")
done
[ "$paths_total" = 2000 ] || fail "the daemons report $paths_total paths done, not 2000"
say "one compiled scene in the shared /dev/shm, mapped by all three daemons (attached at start: ${attached[*]:-none})"
say "passed: image $SIZE_MB MB, build $BUILD_S s, demo $DEMO_S s, daemon start-up $START_S s"
