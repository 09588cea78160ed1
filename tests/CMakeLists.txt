find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary keeps the build short on small machines; tests are grouped by area
# (tests/<area>/<concept>_test.cc) and selectable with --gtest_filter / ctest -R.
file(GLOB_RECURSE ADCC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
list(FILTER ADCC_TEST_SOURCES EXCLUDE REGEX "/tests/ompl/")  # adcc_ompl_tests, below
# The independent oracle is a binary of its own (tests/oracle/): it links only adcc_core, so the
# mutation check can rebuild just the two of them.
list(FILTER ADCC_TEST_SOURCES EXCLUDE REGEX "/oracle/")
add_executable(adcc_tests ${ADCC_TEST_SOURCES} test_util.cc planner/planner_test_util.cc)
# common/src: tests of the library's private BV primitives (internal/); server/src: of the
# daemon's pure rooms (request_ledger.h, admission.h, compile_sandbox.h).
target_include_directories(adcc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/common/src
                                              ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(adcc_tests PRIVATE adcc_core adcc_client adcc_wire adcc_server adcc_compile_sandbox
                                         adcc_build_options GTest::gtest_main fcl)
target_compile_definitions(adcc_tests PRIVATE
  ADCC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ADCC_QUERIES_DIR="${PROJECT_SOURCE_DIR}/bench/queries"
  ADCC_SHARED_DIR="${ADCC_SHARED_DIR}"
  ADCC_CLI_PATH="$<TARGET_FILE:adcc>"
  ADCCD_PATH="$<TARGET_FILE:adccd>"
  ADCC_COMPILE_WORKER_PATH="$<TARGET_FILE:adcc-compile-worker>")
add_dependencies(adcc_tests adcc adccd adcc-compile-worker)
# Tests whose name contains "Long" are the slow randomized sweeps: CI runs them with a bounded
# sample (ADCC_LONG_SAMPLES), developers can run them in full.
gtest_discover_tests(adcc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

add_subdirectory(oracle)

# The installed package works for a downstream project: install into the build tree, then
# configure, build and run tests/cmake_consumer against it.
add_test(NAME CmakeConsumer.InstalledPackageBuildsAndRuns
  COMMAND ${CMAKE_COMMAND} -DADCC_BINARY_DIR=${PROJECT_BINARY_DIR} -DADCC_SOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DADCC_WITH_OMPL=$<BOOL:$<TARGET_EXISTS:adcc_ompl>> -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_consumer/run.cmake)
set_tests_properties(CmakeConsumer.InstalledPackageBuildsAndRuns PROPERTIES TIMEOUT 600)

# The load generator's smoke test (tests/service/load_generator_test.cc) runs the binary.
if(ADCC_BUILD_BENCH)
  target_compile_definitions(adcc_tests PRIVATE ADCC_LOAD_GENERATOR_PATH="$<TARGET_FILE:adcc_load_generator>")
  add_dependencies(adcc_tests adcc_load_generator)
endif()

# A raw DDS participant (plain or with a test identity) in a process of its own, for the DDS
# Security tests (tests/service/security_test.cc).
add_executable(adcc_dds_probe service/dds_probe.cc)
target_link_libraries(adcc_dds_probe PRIVATE adcc_wire adcc_build_options CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(adcc_tests PRIVATE
  ADCC_DDS_PROBE_PATH="$<TARGET_FILE:adcc_dds_probe>"
  ADCC_MAKE_TEST_PKI="${PROJECT_SOURCE_DIR}/scripts/make-test-pki.sh")
add_dependencies(adcc_tests adcc_dds_probe)

# The OMPL bindings (tests/ompl/), only when adcc::ompl is built: a binary of their own, so the
# main suite never needs OMPL. The remote test starts adccd like tests/service/ does.
if(TARGET adcc_ompl)
  file(GLOB ADCC_OMPL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ompl/*_test.cc)
  add_executable(adcc_ompl_tests ${ADCC_OMPL_TEST_SOURCES})
  target_include_directories(adcc_ompl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(adcc_ompl_tests PRIVATE adcc_ompl adcc_client adcc_server adcc_build_options GTest::gtest_main)
  target_compile_definitions(adcc_ompl_tests PRIVATE ADCCD_PATH="$<TARGET_FILE:adccd>")
  add_dependencies(adcc_ompl_tests adccd)
  gtest_discover_tests(adcc_ompl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
