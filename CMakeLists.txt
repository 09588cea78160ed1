cmake_minimum_required(VERSION 3.25)
project(adcc VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Adaptive dynamic collision checking (Schwarzer, Saha, Latombe 2005) as a service")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADCC_BUILD_TESTS "Build the GoogleTest suite" ON)
# The benchmarks (bench/, bench/README.md): off in the quick start's build, on in CI
# (scripts/test.sh). ADCC_BUILD_BENCH, the name before 0.2, still turns them on.
set(_adcc_bench_default OFF)
if(DEFINED ADCC_BUILD_BENCH)
  set(_adcc_bench_default ${ADCC_BUILD_BENCH})
endif()
option(ADCC_BENCH "Build the benchmarks (bench/)" ${_adcc_bench_default})
option(ADCC_BUILD_EXAMPLES "Build the example programs" ON)
option(ADCC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
set(ADCC_MUTATION "" CACHE STRING "Test-only: build a broken core (lambda_half|drop_pair|cell_lie) the oracle tests must reject")
option(ADCC_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)
set(ADCC_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with the shared robot models (models/); optional")

# Warnings and sanitizers go through an interface target, not global flags, so they do not
# leak into consumers of the installed package.
add_library(adcc_build_options INTERFACE)
# Designated initializers that leave defaulted members out are intended (C++20 style).
target_compile_options(adcc_build_options INTERFACE -Wall -Wextra -Wno-unused-parameter
  $<$<COMPILE_LANGUAGE:CXX>:-Wno-missing-field-initializers>)
if(ADCC_SANITIZE)
  target_compile_options(adcc_build_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(adcc_build_options INTERFACE -fsanitize=address,undefined)
endif()
if(ADCC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ADCC_FUZZ=ON needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Coverage instrumentation for the whole project (libFuzzer steers by it) and sanitizers
  # that stop at the first error, so undefined behaviour counts as a crash.
  target_compile_options(adcc_build_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(adcc_build_options INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 scene ids

# One folder per library; data flows one way (docs/architecture.md): scene description ->
# compiled scene -> bounds -> checkers (common/core) -> planners (common/planner) -> the DDS edge
# (wire/) -> client/ and server/.
include(GNUInstallDirs)
add_subdirectory(common)  # adcc::core, adcc::planner
find_package(CycloneDDS 0.10 REQUIRED)
add_subdirectory(idl)     # the wire types (idlc): adcc_idl
add_subdirectory(wire)    # the DDS edge: adcc::wire
add_subdirectory(client)  # adcc::client
add_subdirectory(server)  # adccd, the scene store, the compile sandbox
add_subdirectory(cli)     # adcc, adcc_load_generator
add_subdirectory(python)  # the Python package adcc (ADCC_BUILD_PYTHON, on when pybind11 is found)

# The OMPL bindings (ompl/, adcc::ompl, docs/ompl.md): only when OMPL is found (scripts/
# install-deps.sh installs it); -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON builds without them.
find_package(ompl QUIET)
if(OMPL_FOUND)
  add_subdirectory(ompl)
else()
  message(STATUS "OMPL not found: adcc::ompl (ompl/) not built")
endif()

if(ADCC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ADCC_BUILD_TESTS OR ADCC_FUZZ)
  add_subdirectory(tests/fuzz)  # replay drivers in CTest; libFuzzer targets with ADCC_FUZZ
endif()
if(ADCC_BENCH)
  add_subdirectory(bench)
endif()
if(ADCC_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
