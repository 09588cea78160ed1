# adcc: one file per subcommand group (cli_common.h lists them).
add_executable(adcc main.cc scene_commands.cc check_commands.cc service_commands.cc plan_commands.cc)
target_link_libraries(adcc PRIVATE adcc_core adcc_client adcc_server adcc_build_options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
# The default of --models-dir; the library itself knows no shared folder (LoadOptions::models_dir).
target_compile_definitions(adcc PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")
install(TARGETS adcc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
