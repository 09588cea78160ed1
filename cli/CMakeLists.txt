# adcc: one file per subcommand group (cli_common.h lists them).
add_executable(adcc main.cc scene_commands.cc check_commands.cc service_commands.cc plan_commands.cc)
target_link_libraries(adcc PRIVATE adcc_core adcc_planner adcc_client adcc_scene_store adcc_build_options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# The default of --models-dir; the library itself knows no shared folder (LoadOptions::models_dir).
target_compile_definitions(adcc PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")
install(TARGETS adcc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# adcc_load_generator: open-loop load on adccd with every answer verified (bench/service/load/
# README.md). It reads the result topic raw (adcc::wire) to count finals below the client's
# de-duplication.
add_executable(adcc_load_generator load_generator.cc)
target_link_libraries(adcc_load_generator PRIVATE adcc_client adcc_wire adcc_build_options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(adcc_load_generator PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")
install(TARGETS adcc_load_generator RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
