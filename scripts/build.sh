#!/usr/bin/env bash
# Configures and builds adcc in ./build (Release, two jobs: the reference machine has 2 cores).
# The benchmarks are off unless asked for (-DADCC_BENCH=ON, as scripts/test.sh does).
# Extra arguments go to cmake's configure step, e.g. -DADCC_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${ADCC_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${ADCC_BUILD_TYPE:-Release} "$@" > "$BUILD_DIR.configure.log" 2>&1 || {
  cat "$BUILD_DIR.configure.log" >&2
  exit 1
}
cmake --build "$BUILD_DIR" -j "${ADCC_JOBS:-2}"
