# A lazy planner loop against adccd over DDS (README.md).
add_executable(adcc_example_remote_planner remote_planner.cc)
set_target_properties(adcc_example_remote_planner PROPERTIES OUTPUT_NAME remote_planner)
target_link_libraries(adcc_example_remote_planner PRIVATE adcc::client adcc_build_options CLI11::CLI11)
