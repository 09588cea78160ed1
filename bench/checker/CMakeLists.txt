# Where a certified check's time goes (README.md here).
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
# Its soundness half is a test: tests/core/checker/grazing_test.cc.
adcc_bench(adcc_bench_grazing grazing.cc)
target_link_libraries(adcc_bench_grazing PRIVATE adcc_bench_cells_lib)
# The leaf test against an exact primitive (issue 32 item 2): adcc bound vs FCL tri-tri and FCL GJK.
adcc_bench(adcc_bench_shape_leaf shape_leaf.cc)
target_link_libraries(adcc_bench_shape_leaf PRIVATE fcl)
# Long segments shared with idle workers (issue 32 item 3): the pool with and without the split.
adcc_bench(adcc_bench_pool_split pool_split.cc)
target_link_libraries(adcc_bench_pool_split PRIVATE adcc_bench_cells_lib)
