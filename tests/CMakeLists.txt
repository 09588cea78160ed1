find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library (docs/architecture.md), each linking only what it tests, so a
# change to the planner does not relink DDS:
#   core/<area>/   adcc_core_tests      adcc::core        (the areas of common/core)
#   planner/       adcc_planner_tests   adcc::planner
#   client/        adcc_client_tests    adcc::client (its pure rooms: placement, answer checks)
#   server/        adcc_server_tests    the daemon's pure rooms, request intake, the compile sandbox
#   service/       adcc_service_tests   adccd + adcc::Client on loopback (private DDS domains)
#   cli/           adcc_cli_tests       the adcc command line
#   ompl/          adcc_ompl_tests      adcc::ompl
#   oracle/        adcc_oracle_tests    the independent oracle and the mutation check
#   fuzz/          fuzz_*_replay        the fuzz corpora, replayed with seeded mutations
#   python/        Python.*             the Python package (python/CMakeLists.txt adds them)
#   docs/          Docs.*               every path and link in README.md and docs/ exists
#   cmake_consumer/                     the installed package, from a downstream project
# Tests whose name contains "Long" are the slow randomized sweeps: CI runs them with a bounded
# sample (ADCC_LONG_SAMPLES), developers can run them in full.

# Shared helpers (support/): test data paths, shared-model lookup with clean skipping, RunCli.
add_library(adcc_test_support STATIC support/test_util.cc)
target_include_directories(adcc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adcc_test_support PUBLIC adcc_core GTest::gtest PRIVATE adcc_build_options)
target_compile_definitions(adcc_test_support PUBLIC
  ADCC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ADCC_SHARED_DIR="${ADCC_SHARED_DIR}"
  ADCC_QUERIES_DIR="${PROJECT_SOURCE_DIR}/examples/queries"
  ADCC_CLI_PATH="$<TARGET_FILE:adcc>")

# adcc_test(<binary> <folder glob>... [LIBS ...] [DEPENDS ...] [SOURCES ...]): one binary over the
# *_test.cc files of the folders, registered with CTest test by test.
function(adcc_test name)
  cmake_parse_arguments(T "" "" "FOLDERS;LIBS;DEPENDS;SOURCES;DEFINITIONS" ${ARGN})
  set(sources ${T_SOURCES})
  foreach(f IN LISTS T_FOLDERS)
    file(GLOB_RECURSE s CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f}/*_test.cc)
    list(APPEND sources ${s})
  endforeach()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE adcc_test_support ${T_LIBS} adcc_build_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${T_DEFINITIONS})
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  # PRE_TEST: tests are listed when ctest runs, not after each link (a POST_BUILD listing raced the
  # linker of a parallel build: "Text file busy").
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

adcc_test(adcc_core_tests FOLDERS core LIBS adcc_core fcl)
adcc_test(adcc_planner_tests FOLDERS planner SOURCES planner/planner_test_util.cc LIBS adcc_planner)
adcc_test(adcc_client_tests FOLDERS client LIBS adcc_client adcc_wire)
adcc_test(adcc_server_tests FOLDERS server LIBS adcc_server adcc_compile_sandbox adcc_wire
          DEPENDS adcc-compile-worker
          DEFINITIONS ADCC_COMPILE_WORKER_PATH="$<TARGET_FILE:adcc-compile-worker>")
# The CLI, in process and through a daemon (plan_cli_test.cc starts adccd like service/ does).
adcc_test(adcc_cli_tests FOLDERS cli LIBS adcc_client adcc_scene_store DEPENDS adcc adccd adcc-compile-worker
          DEFINITIONS ADCCD_PATH="$<TARGET_FILE:adccd>")

# A raw DDS participant (plain or with a test identity) in a process of its own, for the DDS
# Security tests (service/security_test.cc).
add_executable(adcc_dds_probe service/dds_probe.cc)
target_link_libraries(adcc_dds_probe PRIVATE adcc_wire adcc_build_options CLI11::CLI11 nlohmann_json::nlohmann_json)
# The daemon and the client together, on loopback with private DDS domain ids.
adcc_test(adcc_service_tests FOLDERS service SOURCES planner/planner_test_util.cc
          LIBS adcc_client adcc_wire adcc_planner adcc_scene_store
          DEPENDS adcc adccd adcc-compile-worker adcc_load_generator adcc_dds_probe
          DEFINITIONS ADCCD_PATH="$<TARGET_FILE:adccd>"
                      ADCC_LOAD_GENERATOR_PATH="$<TARGET_FILE:adcc_load_generator>"
                      ADCC_DDS_PROBE_PATH="$<TARGET_FILE:adcc_dds_probe>"
                      ADCC_MAKE_TEST_PKI="${PROJECT_SOURCE_DIR}/scripts/make-test-pki.sh")

add_subdirectory(oracle)

# The OMPL bindings (ompl/), only when adcc::ompl is built. The remote test starts adccd like
# service/ does.
if(TARGET adcc_ompl)
  adcc_test(adcc_ompl_tests FOLDERS ompl LIBS adcc_ompl adcc_client adcc_server DEPENDS adccd
            DEFINITIONS ADCCD_PATH="$<TARGET_FILE:adccd>")
endif()

# The installed package works for a downstream project: install into the build tree, then
# configure, build and run tests/cmake_consumer against it.
add_test(NAME CmakeConsumer.InstalledPackageBuildsAndRuns
  COMMAND ${CMAKE_COMMAND} -DADCC_BINARY_DIR=${PROJECT_BINARY_DIR} -DADCC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DADCC_WITH_OMPL=$<BOOL:$<TARGET_EXISTS:adcc_ompl>> -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_consumer/run.cmake)
set_tests_properties(CmakeConsumer.InstalledPackageBuildsAndRuns PROPERTIES TIMEOUT 600)

# Every path and link that README.md, docs/ and the bench READMEs cite exists (docs/check_links.py).
find_program(ADCC_PYTHON3 NAMES python3 REQUIRED)
add_test(NAME Docs.LinksAndPathsExist COMMAND ${ADCC_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${PROJECT_SOURCE_DIR})
