# Planners (README.md here): Tables IV and V (SBL vs A-SBL), Table VII (random walk and
# smoothing), A-SBL in process against A-SBL through adccd, and OMPL's planners with adcc.
adcc_bench(adcc_bench_planning planning_tables.cc)
adcc_bench_service(adcc_bench_planner_remote planner_remote.cc)
adcc_bench(adcc_bench_table7 table7_walk.cc)
if(TARGET adcc_ompl)
  adcc_bench(adcc_bench_peer_planner peer_planner.cc)
  target_link_libraries(adcc_bench_peer_planner PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
  adcc_bench_service(adcc_bench_ompl_planners ompl_planners.cc)
  target_link_libraries(adcc_bench_ompl_planners PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
else()
  message(STATUS "adcc::ompl not built (OMPL not found): the OMPL planner benchmarks are not built")
endif()
