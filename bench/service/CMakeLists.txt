# The service (README.md here): throughput and cache through adccd, the compile sandbox's cost,
# the Python binding's overhead; load/ holds the load and fault scripts (they run
# adcc_load_generator, built with the CLI).
adcc_bench_service(adcc_bench_service service_bench.cc)
# What compiling an upload in an adcc-compile-worker process costs against compiling in adccd.
adcc_bench(adcc_bench_compile_sandbox compile_sandbox.cc)
target_link_libraries(adcc_bench_compile_sandbox PRIVATE adcc_compile_sandbox)
target_compile_definitions(adcc_bench_compile_sandbox PRIVATE
                           ADCC_COMPILE_WORKER_PATH="$<TARGET_FILE:adcc-compile-worker>")
add_dependencies(adcc_bench_compile_sandbox adcc-compile-worker)
# The C++ side of python_overhead.py: the same batch through CheckerPool, timed.
adcc_bench(adcc_bench_python_baseline python_overhead_baseline.cc)
# One robot, many worlds through adccd: world updates of MotionBenchMaker's Panda worlds.
adcc_bench_service(adcc_bench_world_updates world_updates.cc)
