# Installs adcc into <build>/consumer-install, then configures, builds and runs the consumer
# project twice: core only, with Cyclone DDS and OMPL hidden (a core user needs neither), and
# with the client and (when ADCC_WITH_OMPL) ompl components.
set(prefix ${ADCC_BINARY_DIR}/consumer-install)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${ADCC_BINARY_DIR} --prefix ${prefix} RESULT_VARIABLE rc OUTPUT_QUIET)
if(rc)
  message(FATAL_ERROR "install failed: ${rc}")
endif()

function(consumer_run work programs)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${ADCC_SOURCE_DIR}/tests/cmake_consumer -B ${work}
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${ARGN} RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "configure failed (${ARGN}): ${rc}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${work} -j 2 RESULT_VARIABLE rc)
  if(rc)
    message(FATAL_ERROR "build failed (${ARGN}): ${rc}")
  endif()
  foreach(p IN LISTS programs)
    execute_process(COMMAND ${work}/${p} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
    if(rc)
      message(FATAL_ERROR "${p} failed (${rc}): ${out}")
    endif()
    message(STATUS "${p}: ${out}")
  endforeach()
endfunction()

consumer_run(${ADCC_BINARY_DIR}/consumer-build-core "consumer;consumer_planner;consumer_planner_via_core" -DADCC_CONSUMER_CORE_ONLY=ON
             -DCMAKE_DISABLE_FIND_PACKAGE_CycloneDDS=ON -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON)
if(ADCC_WITH_OMPL)
  consumer_run(${ADCC_BINARY_DIR}/consumer-build "consumer_client;consumer_ompl" -DADCC_CONSUMER_OMPL=ON)
else()
  consumer_run(${ADCC_BINARY_DIR}/consumer-build "consumer_client")
endif()
