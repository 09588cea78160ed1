# The paper's checker tables and figures (README.md here).
adcc_bench(adcc_bench_table1 table1_distance.cc)
# Its per-BV-pair microbenchmark times the library's BV-pair primitives
# (adcc/proximity/detail/pair_view.h) against FCL's.
target_link_libraries(adcc_bench_table1 PRIVATE fcl)
adcc_bench(adcc_bench_fig9 fig9_motion_bounds.cc)
adcc_bench(adcc_bench_table3 table3_colliding.cc)
adcc_bench(adcc_bench_table6 table6_free.cc)
adcc_bench(adcc_bench_table11 table11_refined.cc)
adcc_bench(adcc_bench_tables8_10 tables8_10_bad_cases.cc)
adcc_bench(adcc_bench_threads threads_cache.cc)
