# Benchmark drivers: one per paper table or figure. Each prints our figures beside the paper's,
# as ratios to a baseline measured in the same run, and writes CSV/Markdown (and PNG plots)
# under bench/results/.
set(ADCC_BENCH_RESULTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/results")
function(adcc_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE adcc_core adcc_build_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE ADCC_BENCH_RESULTS_DIR="${ADCC_BENCH_RESULTS_DIR}"
    ADCC_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")
endfunction()

adcc_bench(adcc_bench_table1 table1_distance.cc)
# Its per-BV-pair microbenchmark times the library's private primitives against FCL's.
target_include_directories(adcc_bench_table1 PRIVATE ${PROJECT_SOURCE_DIR}/common/src)
target_link_libraries(adcc_bench_table1 PRIVATE fcl)
adcc_bench(adcc_bench_fig9 fig9_motion_bounds.cc)
adcc_bench(adcc_bench_table3 table3_colliding.cc)
adcc_bench(adcc_bench_table6 table6_free.cc)
adcc_bench(adcc_bench_table11 table11_refined.cc)
adcc_bench(adcc_bench_tables8_10 tables8_10_bad_cases.cc)
adcc_bench(adcc_bench_threads threads_cache.cc)
# What compiling an upload in an adcc-compile-worker process costs against compiling in adccd.
adcc_bench(adcc_bench_compile_sandbox compile_sandbox.cc)
target_include_directories(adcc_bench_compile_sandbox PRIVATE ${PROJECT_SOURCE_DIR}/server/src)
target_link_libraries(adcc_bench_compile_sandbox PRIVATE adcc_compile_sandbox)
target_compile_definitions(adcc_bench_compile_sandbox PRIVATE
                           ADCC_COMPILE_WORKER_PATH="$<TARGET_FILE:adcc-compile-worker>")
add_dependencies(adcc_bench_compile_sandbox adcc-compile-worker)

# Cells of the peer benchmarks (bench/cells/README.md): a seeded generator and its file export.
add_library(adcc_bench_cells_lib STATIC cells/cells.cc)
target_link_libraries(adcc_bench_cells_lib PUBLIC adcc_core PRIVATE adcc_build_options)
target_include_directories(adcc_bench_cells_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
adcc_bench(adcc_bench_cells cells/export_cells.cc)
target_link_libraries(adcc_bench_cells PRIVATE adcc_bench_cells_lib)
# Where a certified check's work goes, per verdict, on the peer benchmark's segments.
adcc_bench(adcc_bench_breakdown breakdown.cc)
target_link_libraries(adcc_bench_breakdown PRIVATE adcc_bench_cells_lib)
# Cell certificates (issue 20): the default checker with and without them, compile time and blob size.
adcc_bench(adcc_bench_cell_certificates cell_certificates.cc)
target_link_libraries(adcc_bench_cell_certificates PRIVATE adcc_bench_cells_lib)
# One long segment split over threads (CheckSegmentOnThreads) against one thread.
adcc_bench(adcc_bench_one_segment one_segment.cc)
target_link_libraries(adcc_bench_one_segment PRIVATE adcc_bench_cells_lib)
# The tail of a batch on the pool (issue 20): idle-worker time and what a tail split could win.
adcc_bench(adcc_bench_pool_tail pool_tail.cc)
target_link_libraries(adcc_bench_pool_tail PRIVATE adcc_bench_cells_lib)
# Grazing contacts on the cells (issue 9): segments ending just short of / past a first contact.
adcc_bench(adcc_bench_grazing grazing.cc)
target_link_libraries(adcc_bench_grazing PRIVATE adcc_bench_cells_lib)
if(ADCC_BUILD_TESTS)
  # Exits 1 when a checker calls a segment ending just past a contact free.
  add_test(NAME BenchGrazing.PastContactNeverFree
           COMMAND adcc_bench_grazing --cells fig11a,fig1a --segments 3 --budget 2)
  set_tests_properties(BenchGrazing.PastContactNeverFree PROPERTIES LABELS "bench;slow"
                       ENVIRONMENT "ADCC_BENCH_RESULTS=${CMAKE_CURRENT_BINARY_DIR}/results")
endif()
if(ADCC_BUILD_TESTS)
  add_test(NAME BenchCells.ExportReadsBackTheSameCells
           COMMAND adcc_bench_cells --out ${CMAKE_CURRENT_BINARY_DIR}/cells_check --segments 5 --check 1)
  set_tests_properties(BenchCells.ExportReadsBackTheSameCells PROPERTIES LABELS "bench;slow")
endif()

# Load testing of adccd (bench/load/README.md): the generator runs on adcc::Client and reads
# the result topic raw (adcc::wire) to count finals below the client's de-duplication.
adcc_bench(adcc_load_generator load/load_generator.cc)
target_link_libraries(adcc_load_generator PRIVATE adcc_client adcc_wire nlohmann_json::nlohmann_json)

# Drivers of the service: they also link adcc::client, and start the adccd built here.
function(adcc_bench_service name source)
  adcc_bench(${name} ${source})
  target_link_libraries(${name} PRIVATE adcc_client)
  target_compile_definitions(${name} PRIVATE ADCC_BENCH_ADCCD="$<TARGET_FILE:adccd>")
  add_dependencies(${name} adccd)
endfunction()

adcc_bench_service(adcc_bench_service service_bench.cc)

# Peer benchmarks against OMPL + FCL (issue 9) and the OMPL bindings' planner benchmark
# (issue 15): only when adcc::ompl is built (OMPL found). The core library never depends on it.
if(TARGET adcc_ompl)
  adcc_bench(adcc_bench_peer_ompl peer_ompl.cc)
  target_link_libraries(adcc_bench_peer_ompl PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
  adcc_bench(adcc_bench_peer_planner peer_planner.cc)
  target_link_libraries(adcc_bench_peer_planner PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
  adcc_bench_service(adcc_bench_ompl_planners ompl_planners.cc)
  target_link_libraries(adcc_bench_ompl_planners PRIVATE adcc_bench_cells_lib adcc_ompl fcl)
  if(ADCC_BUILD_TESTS)
    add_test(NAME BenchPeerOmpl.QuickRun COMMAND adcc_bench_peer_ompl --quick 1)
    set_tests_properties(BenchPeerOmpl.QuickRun PROPERTIES LABELS "bench;slow"
                         ENVIRONMENT "ADCC_BENCH_RESULTS=${CMAKE_CURRENT_BINARY_DIR}/results")
  endif()
else()
  message(STATUS "adcc::ompl not built (OMPL not found): the OMPL benchmarks are not built")
endif()
# Planners (Section V-D, V-E): Tables IV and V (SBL vs A-SBL), Table VII (random walk and
# smoothing), and A-SBL in process against A-SBL through adccd.
adcc_bench(adcc_bench_planning planning_tables.cc)
adcc_bench_service(adcc_bench_planner_remote planner_remote.cc)
adcc_bench(adcc_bench_table7 table7_walk.cc)
