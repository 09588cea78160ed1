# adcc_scene_store: the shared-memory segment format and store (scene_store.h), linked by the
# daemon and by the CLI (`adcc scenes list/remove`), which does not link the daemon.
add_library(adcc_scene_store STATIC src/scene_store.cc)
target_include_directories(adcc_scene_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcc_scene_store PUBLIC adcc_core PRIVATE adcc_build_options rt)

# The compile sandbox (src/compile_sandbox.h): adccd compiles each upload in a process of
# adcc-compile-worker, installed beside it (adccd looks for it in its own folder).
add_library(adcc_compile_sandbox STATIC src/compile_sandbox.cc)
target_link_libraries(adcc_compile_sandbox PUBLIC adcc_core PRIVATE adcc_build_options)
add_executable(adcc-compile-worker src/compile_worker_main.cc)
target_link_libraries(adcc-compile-worker PRIVATE adcc_compile_sandbox adcc_build_options)
install(TARGETS adcc-compile-worker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# adccd, the batch checking daemon (server/include/adcc/server/server.h; its rooms are listed
# in src/server_impl.h).
add_library(adcc_server STATIC src/server.cc src/check_requests.cc src/scene_uploads.cc src/status_publisher.cc
                               src/admission.cc src/request_intake.cc src/result_writer.cc src/partition_writers.cc
                               src/event_log.cc)
target_include_directories(adcc_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcc_server PUBLIC adcc_core adcc_wire adcc_scene_store nlohmann_json::nlohmann_json
                      PRIVATE adcc_compile_sandbox adcc_build_options)
add_executable(adccd src/main.cc)
target_link_libraries(adccd PRIVATE adcc_server adcc_build_options CLI11::CLI11)
add_dependencies(adccd adcc-compile-worker)  # a build of adccd can compile uploads
install(TARGETS adccd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
