# Peer benchmarks (README.md here): OMPL + FCL on the same segments (issue 9). hpp-core is a
# project of its own (hpp/), never part of this build.
if(TARGET adcc_ompl)
  adcc_bench(adcc_bench_peer_ompl peer_ompl.cc)
  target_link_libraries(adcc_bench_peer_ompl PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
else()
  message(STATUS "adcc::ompl not built (OMPL not found): adcc_bench_peer_ompl is not built")
endif()
