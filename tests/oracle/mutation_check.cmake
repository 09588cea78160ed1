# Mutation check of the tests (issue 19): builds adcc_core with each deliberate bug of
# ADCC_MUTATION (lambda_half: every motion bound halved; drop_pair: the last candidate pair
# lost; cell_lie: every cell-certificate box "certified" without a proof; shape_lie: exact
# primitive obstacles bounded as if half their size) in one small build tree, runs the independent oracle test against it, and passes only
# if the oracle test FAILS with a soundness finding each time. It proves the oracle can fail.
# With Ninja one tree serves both (switching the mutation recompiles the one source file);
# with Makefiles every object depends on the target's flags, so each mutation gets its own tree.
#   cmake -DADCC_SOURCE_DIR=... -DADCC_BINARY_DIR=... [-DLAUNCHER=ccache] [-DFILTER=...] [-DJOBS=2]
#         [-DMUTATIONS=cell_lie] -P mutation_check.cmake
find_program(NINJA ninja)
if(NOT DEFINED FILTER)
  set(FILTER "*")
endif()
if(NOT DEFINED JOBS)
  set(JOBS 2)
endif()
set(generator_args "")
if(NINJA)
  set(generator_args -G Ninja)
endif()
set(launcher_args "")
if(LAUNCHER)
  set(launcher_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
if(NOT DEFINED MUTATIONS)
  set(MUTATIONS lambda_half drop_pair cell_lie shape_lie)
endif()
foreach(mutation ${MUTATIONS})
  if(NINJA)
    set(tree "${ADCC_BINARY_DIR}/mutation-check")
  else()
    set(tree "${ADCC_BINARY_DIR}/mutation-check-${mutation}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} ${generator_args} -S ${ADCC_SOURCE_DIR} -B ${tree} -DCMAKE_BUILD_TYPE=Release
                          -DADCC_MUTATION=${mutation} -DADCC_BENCH=OFF -DADCC_BUILD_EXAMPLES=OFF
                          -DCMAKE_CXX_COMPILER=${CXX} ${launcher_args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mutation ${mutation}: configure failed:\n${out}")
  endif()
  # Only the core and the oracle test, two jobs.
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${tree} --target adcc_oracle_tests -j ${JOBS}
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
  # (--gtest_fail_fast: the findings of the first failing scene.)
  string(REGEX MATCHALL "(MISSED COLLISION|certified-free prefix)[^\n]*" dynamic "${out}")
  string(REGEX MATCHALL "PAIR LACKING[^\n]*" lacking "${out}")
  list(LENGTH dynamic n_dynamic)
  list(LENGTH lacking n_lacking)
  if(n_dynamic EQUAL 0 AND n_lacking EQUAL 0)
    message(FATAL_ERROR "mutation ${mutation}: the oracle test failed without a soundness finding:\n${out}")
  endif()
  list(JOIN dynamic "\n  " dynamic)
  list(JOIN lacking "\n  " lacking)
  message(STATUS "mutation ${mutation} caught: ${n_dynamic} motion(s) called free that collide, "
                 "${n_lacking} pair(s) lacking\n  ${dynamic}\n  ${lacking}\n${counts}")
endforeach()
