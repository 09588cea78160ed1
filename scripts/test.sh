#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and pass every test.
# ADCC_LONG_SAMPLES=N scales the randomized sweeps up (CI runs the bounded default).
# ADCC_CONTAINER_TEST=1 also runs scripts/container-test.sh (the image and the compose file)
# afterwards: an image build takes ~15 minutes on 2 cores, too long for every CI run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DADCC_BUILD_TESTS=ON -DADCC_BENCH=ON > build.log 2>&1 || { tail -60 build.log >&2; echo "build failed (build.log)" >&2; exit 1; }
echo "adcc: build done; running tests"
ctest --test-dir "${ADCC_BUILD_DIR:-build}" -j "${ADCC_JOBS:-2}" --output-on-failure --timeout 900
if [ "${ADCC_CONTAINER_TEST:-0}" = 1 ]; then
  rc=0
  scripts/container-test.sh || rc=$?
  [ "$rc" = 77 ] && echo "adcc: container test skipped: no working container engine here"
  [ "$rc" = 0 ] || [ "$rc" = 77 ] || exit "$rc"
else
  echo "adcc: container test skipped (ADCC_CONTAINER_TEST=1 runs scripts/container-test.sh: a ~15 min image build)"
fi
