# Planning with OMPL's SimpleSetup and adcc (README.md): built when adcc::ompl is.
add_executable(adcc_example_ompl_planning ompl_planning.cc)
set_target_properties(adcc_example_ompl_planning PROPERTIES OUTPUT_NAME ompl_planning)
target_link_libraries(adcc_example_ompl_planning PRIVATE adcc::ompl adcc::client adcc_build_options)
