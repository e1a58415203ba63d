# Google Benchmark micro-benchmarks (off the test path): build with -DFRDP_BUILD_BENCH=ON.
add_executable(frdp_bench bench_core.cpp)
target_link_libraries(frdp_bench PRIVATE frdp_core benchmark::benchmark)

# Draws bench/results/scaling.csv (bench/scaling.sh) as SVG.
add_executable(frdp_scaling_plot scaling_plot.cpp)
target_link_libraries(frdp_scaling_plot PRIVATE frdp_plots frdp_core)
target_compile_definitions(frdp_bench PRIVATE FRDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The FR volume decided by box exits, per face (issue 13's box study).
add_executable(frdp_box_exits box_exits.cpp)
target_include_directories(frdp_box_exits PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frdp_box_exits PRIVATE frdp_analysis CLI11::CLI11)
