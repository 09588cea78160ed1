# MotionBenchMaker's Panda problems from their MoveIt files (README.md here): adcc's certified
# planners against OMPL's RRTConnect with FCL and sampled motion checks. Needs OMPL.
if(TARGET adcc_ompl)
  adcc_bench_service(adcc_bench_mbm mbm.cc)  # --daemon-scenario plans through an adccd it starts
  target_link_libraries(adcc_bench_mbm PRIVATE adcc_ompl fcl yaml-cpp)
else()
  message(STATUS "adcc::ompl not built (OMPL not found): adcc_bench_mbm is not built")
endif()
