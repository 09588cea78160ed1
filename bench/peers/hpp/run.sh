#!/usr/bin/env bash
# The hpp-core peer benchmark, one command (bench/peers/hpp/README.md):
#
#   bench/peers/hpp/run.sh [peer_hpp options...]     # e.g. --only ur10_thin,fig11a --samples 2000
#
# 1. bench/peers/hpp/setup.sh: the venv with the pinned hpp-core wheels (build/venv-hpp, or $ADCC_HPP_VENV);
# 2. builds bench/peers/hpp (its own CMake project) in build/hpp, and adcc's CLI in build/ if missing;
# 3. exports the benchmark cells (bench/cells/README.md) to build/cells unless they are there
#    ($ADCC_BENCH_CELLS: the exporter binary, default build/bench/adcc_bench_cells; 150 segments, seed 1);
# 4. runs peer_hpp, which writes bench/results/peer_hpp.{md,csv}.
# Benchmark-only: never part of the product build or of CI.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
cd "$root"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}"
prefix="$(bench/peers/hpp/setup.sh "${ADCC_HPP_VENV:-$root/build/venv-hpp}" 2>/dev/null | tail -1)"
[[ -d "$prefix" ]] || { echo "run.sh: bench/peers/hpp/setup.sh gave no cmeel prefix (run it alone to see why)" >&2; exit 1; }

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
if [[ ! -x build/cli/adcc ]]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DADCC_BENCH=ON "${launcher[@]}"
  cmake --build build -j2 --target adcc
fi
cmake -S bench/peers/hpp -B build/hpp -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" >/dev/null
cmake --build build/hpp -j2

cells_bin="${ADCC_BENCH_CELLS:-$root/build/bench/adcc_bench_cells}"
if [[ ! -f build/cells/.complete ]]; then
  if [[ ! -x "$cells_bin" ]]; then
    { cmake -S . -B build -DADCC_BENCH=ON >/dev/null && cmake --build build -j2 --target adcc_bench_cells; } 2>/dev/null ||
      { echo "run.sh: no cell exporter ($cells_bin); set ADCC_BENCH_CELLS or build adcc_bench_cells" >&2; exit 1; }
  fi
  "$cells_bin" --out build/cells --segments 150 --seed 1
  touch build/cells/.complete
fi
build/hpp/peer_hpp --cells build/cells --adcc build/cli/adcc --out bench/results/peer_hpp "$@"
