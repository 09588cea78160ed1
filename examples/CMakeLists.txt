# Example programs (built by default; ADCC_BUILD_EXAMPLES=OFF skips them).
add_subdirectory(remote_planner)
if(TARGET adcc_ompl)
  add_subdirectory(ompl_planning)  # OMPL's SimpleSetup with adcc::ompl
endif()
