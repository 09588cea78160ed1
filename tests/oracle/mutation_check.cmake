# Mutation check of the tests (issue 19): builds adcc_core with each deliberate bug of
# ADCC_MUTATION (lambda_half: every motion bound halved; drop_pair: the last candidate pair
# lost) in one small build tree, runs the independent oracle test against it, and passes only
# if the oracle test FAILS with a soundness finding each time. It proves the oracle can fail.
# One tree for both: switching the mutation recompiles one source file each time.
#   cmake -DADCC_SOURCE_DIR=... -DADCC_BINARY_DIR=... [-DLAUNCHER=ccache] [-DFILTER=...] -P mutation_check.cmake
set(tree "${ADCC_BINARY_DIR}/mutation-check")
if(NOT DEFINED FILTER)
  set(FILTER "*")
endif()
set(launcher_args "")
if(LAUNCHER)
  set(launcher_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
foreach(mutation lambda_half drop_pair)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${ADCC_SOURCE_DIR} -B ${tree} -DCMAKE_BUILD_TYPE=Release
                          -DADCC_MUTATION=${mutation} -DADCC_BUILD_BENCH=OFF -DADCC_BUILD_EXAMPLES=OFF
                          -DCMAKE_CXX_COMPILER=${CXX} ${launcher_args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mutation ${mutation}: configure failed:\n${out}")
  endif()
  # Only the core and the oracle test, two jobs.
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${tree} --target adcc_oracle_tests -j 2
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mutation ${mutation}: build failed:\n${out}")
  endif()
  execute_process(COMMAND ${tree}/tests/oracle/adcc_oracle_tests --gtest_filter=${FILTER} --gtest_fail_fast
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  string(REGEX MATCHALL "\\[oracle\\][^\n]*" counts "${out}")
  string(REPLACE ";" "\n" counts "${counts}")
  if(rc EQUAL 0)
    message(FATAL_ERROR "mutation ${mutation} SURVIVED: the oracle tests passed against a broken core\n${counts}")
  endif()
  # The failure must be a soundness finding, not a crash or a setup error.
  string(REGEX MATCH "(MISSED COLLISION|certified-free prefix)[^\n]*" finding "${out}")
  if(finding STREQUAL "")
    message(FATAL_ERROR "mutation ${mutation}: the oracle test failed without a soundness finding:\n${out}")
  endif()
  message(STATUS "mutation ${mutation} caught: ${finding}\n${counts}")
endforeach()
