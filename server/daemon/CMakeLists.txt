# adccd, the batch checking daemon (include/adcc/server/server.h; its rooms are listed in
# src/detail/server_impl.h). admission.h and request_ledger.h are the pure rooms its tests reach.
add_library(adcc_server STATIC src/server.cc src/check_requests.cc src/scene_uploads.cc src/status_publisher.cc
                               src/admission.cc src/request_intake.cc src/result_writer.cc src/partition_writers.cc
                               src/event_log.cc)
target_include_directories(adcc_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(adcc_server PUBLIC adcc_core adcc_wire adcc_scene_store nlohmann_json::nlohmann_json
                      PRIVATE adcc_compile_sandbox adcc_build_options)
add_executable(adccd src/main.cc)
target_link_libraries(adccd PRIVATE adcc_server adcc_compile_sandbox adcc_build_options CLI11::CLI11)
add_dependencies(adccd adcc-compile-worker)  # a build of adccd can compile uploads
install(TARGETS adccd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(adccd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/server)
