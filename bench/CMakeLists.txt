# The benchmarks (bench/README.md), grouped by what they measure; built with -DADCC_BENCH=ON.
#   paper/     the paper's checker tables and figures (Tables I, III, VI, VIII-XI, Fig. 9, 13)
#   planners/  the paper's planning tables (IV, V, VII), OMPL planners, planning through adccd
#   checker/   where a certified check's time goes: breakdown, certificates, threads, grazing
#   peers/     OMPL + FCL and hpp-core on the same segments
#   service/   adccd: throughput, cache, the compile sandbox, load (service/load/), Python
#   mbm/       MotionBenchMaker's Panda problems from their MoveIt files (certified vs OMPL + FCL)
# Each driver prints our figures beside the paper's or a peer's, as ratios to a baseline measured
# in the same run, and writes CSV/Markdown (and PNG plots) under bench/results/. Every binary
# lands in build/bench/ whatever its group.
set(ADCC_BENCH_RESULTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/results")
set(ADCC_BENCH_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")
function(adcc_bench name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE adcc_core adcc_planner adcc_build_options)
  target_include_directories(${name} PRIVATE ${ADCC_BENCH_ROOT})
  target_compile_definitions(${name} PRIVATE ADCC_BENCH_RESULTS_DIR="${ADCC_BENCH_RESULTS_DIR}"
    ADCC_BENCH_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}" ADCC_SHARED_DIR="${ADCC_SHARED_DIR}"
    ADCC_QUERIES_DIR="${PROJECT_SOURCE_DIR}/examples/queries")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()
# Drivers of the service: they also link adcc::client, and start the adccd built here.
function(adcc_bench_service name source)
  adcc_bench(${name} ${source})
  target_link_libraries(${name} PRIVATE adcc_client)
  target_compile_definitions(${name} PRIVATE ADCC_BENCH_ADCCD="$<TARGET_FILE:adccd>")
  add_dependencies(${name} adccd)
endfunction()

# Cells of the peer benchmarks (cells/README.md): a seeded generator and its file export.
add_library(adcc_bench_cells_lib STATIC cells/cells.cc)
target_link_libraries(adcc_bench_cells_lib PUBLIC adcc_core PRIVATE adcc_build_options)
target_include_directories(adcc_bench_cells_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(adcc_bench_cells_lib PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")  # mbm_* cells
adcc_bench(adcc_bench_cells cells/export_cells.cc)
target_link_libraries(adcc_bench_cells PRIVATE adcc_bench_cells_lib)

add_subdirectory(paper)
add_subdirectory(planners)
add_subdirectory(checker)
add_subdirectory(peers)
add_subdirectory(service)
add_subdirectory(mbm)

# Quick runs that keep the drivers honest in CI (labels bench;slow): they read back what they
# wrote or run a reduced table. Soundness tests live in tests/ (e.g. Grazing.PastContactNeverFree).
if(ADCC_BUILD_TESTS)
  add_test(NAME BenchCells.ExportReadsBackTheSameCells
           COMMAND adcc_bench_cells --out ${CMAKE_CURRENT_BINARY_DIR}/cells_check --segments 5 --check 1)
  set_tests_properties(BenchCells.ExportReadsBackTheSameCells PROPERTIES LABELS "bench;slow")
  if(TARGET adcc_bench_peer_ompl)
    add_test(NAME BenchPeerOmpl.QuickRun COMMAND adcc_bench_peer_ompl --quick 1)
    set_tests_properties(BenchPeerOmpl.QuickRun PROPERTIES LABELS "bench;slow"
                         ENVIRONMENT "ADCC_BENCH_RESULTS=${CMAKE_CURRENT_BINARY_DIR}/results")
  endif()
endif()
