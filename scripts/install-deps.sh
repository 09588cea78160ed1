#!/usr/bin/env bash
# Installs the Debian 12 packages adcc needs, only those missing. Idempotent and quiet:
# prints one line when everything is present. Needs root (or sudo) for apt-get.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libfcl-dev libassimp-dev liburdfdom-dev libtinyxml2-dev
  cyclonedds-dev cyclonedds-tools
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib
  python3-dev python3-numpy python3-pytest pybind11-dev python3-pybind11  # the Python package (python/)
  openssl  # scripts/make-test-pki.sh: the DDS Security profile's test PKI (docs/service.md)
  ninja-build  # tests/oracle/mutation_check.cmake: one tree for both mutations (one file rebuilt)
)
# OMPL 1.5 for the OMPL bindings (ompl/, adcc::ompl) and the OMPL benchmarks, by default;
# ADCC_WITH_OMPL=0 skips them (the core and the service build without OMPL). OMPL 1.5 links
# Boost libraries whose -dev packages it does not pull in (DEPENDENCIES.md).
if [ "${ADCC_WITH_OMPL:-1}" != "0" ]; then
  PACKAGES+=(
    libompl-dev
    libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  )
fi
# Optional: ADCC_FUZZ_TOOLS=1 adds clang and its libFuzzer/sanitizer runtime for scripts/fuzz.sh
# (the product and the CTest replay of the fuzz corpora build with g++ alone).
if [ "${ADCC_FUZZ_TOOLS:-0}" = "1" ]; then
  PACKAGES+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "adcc: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "adcc: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" > /tmp/adcc-apt.log 2>&1 || {
  tail -20 /tmp/adcc-apt.log >&2
  echo "adcc: apt-get install failed (full log: /tmp/adcc-apt.log)" >&2
  exit 1
}
echo "adcc: installed ${#missing[@]} package(s)"
