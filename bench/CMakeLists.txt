# Google Benchmark micro-benchmarks (off the test path): build with -DFRDP_BUILD_BENCH=ON.
add_executable(frdp_bench bench_core.cpp)
target_link_libraries(frdp_bench PRIVATE frdp_core benchmark::benchmark)
target_compile_definitions(frdp_bench PRIVATE FRDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
