# The compile sandbox (adcc/server/compile_sandbox.h): adccd compiles each upload in a process of
# adcc-compile-worker, installed beside it (adccd looks for it in its own folder).
add_library(adcc_compile_sandbox STATIC src/compile_sandbox.cc)
target_include_directories(adcc_compile_sandbox PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcc_compile_sandbox PUBLIC adcc_core PRIVATE adcc_build_options)
add_executable(adcc-compile-worker src/compile_worker_main.cc)
target_link_libraries(adcc-compile-worker PRIVATE adcc_compile_sandbox adcc_build_options)
install(TARGETS adcc-compile-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Beside adccd in the build tree too (build/server/), where the daemon looks for it.
set_target_properties(adcc-compile-worker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/server)
