# adccd, the batch checking daemon (server/include/adcc/server/server.h).
add_library(adcc_server STATIC src/server.cc src/request_intake.cc src/result_writer.cc src/partition_writers.cc src/scene_store.cc src/event_log.cc)
target_include_directories(adcc_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcc_server PUBLIC adcc_core adcc_wire nlohmann_json::nlohmann_json
                      PRIVATE adcc_build_options rt)
add_executable(adccd src/main.cc)
target_link_libraries(adccd PRIVATE adcc_server adcc_build_options CLI11::CLI11)
install(TARGETS adccd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
