# Google Benchmark micro-benchmarks (off the test path): build with -DFRDP_BUILD_BENCH=ON.
add_executable(frdp_bench bench_core.cpp)
target_link_libraries(frdp_bench PRIVATE frdp_core benchmark::benchmark)

# Draws bench/results/scaling.csv (bench/scaling.sh) as SVG.
add_executable(frdp_scaling_plot scaling_plot.cpp)
target_link_libraries(frdp_scaling_plot PRIVATE frdp_plots frdp_core)
target_compile_definitions(frdp_bench PRIVATE FRDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
