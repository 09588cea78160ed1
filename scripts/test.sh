#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build, and pass every test.
# ADCC_LONG_SAMPLES=N scales the randomized sweeps up (CI runs the bounded default).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh > build.log 2>&1 || { tail -60 build.log >&2; echo "build failed (build.log)" >&2; exit 1; }
echo "adcc: build done; running tests"
ctest --test-dir "${ADCC_BUILD_DIR:-build}" -j "${ADCC_JOBS:-2}" --output-on-failure --timeout 900
