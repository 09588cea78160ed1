add_executable(adcc adcc_main.cc)
target_link_libraries(adcc PRIVATE adcc_core adcc_build_options CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS adcc RUNTIME DESTINATION bin)
