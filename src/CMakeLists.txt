# frdp_core: grid → model → dynamics → solve → regions → frpi, baselines, learn, plus io.
# The built-in models (models/) are compiled into it too, so the registry can name them.
add_library(frdp_core STATIC
  common/error.cpp
  common/memory.cpp
  common/progress.cpp
  grid/cells.cpp
  grid/grid.cpp
  grid/slice.cpp
  control/controller.cpp
  model/params.cpp
  model/model.cpp
  model/grid_spec.cpp
  model/data_dirs.cpp
  dynamics/integrator.cpp
  dynamics/shifted_paths.cpp
  dynamics/successors.cpp
  dynamics/successor_table.cpp
  dynamics/table_layout.cpp
  sound/cell_image.cpp
  sound/bracket.cpp
  sound/predecessors.cpp
  solve/fr_operator.cpp
  solve/risky_bellman.cpp
  solve/memory_estimate.cpp
  solve/solver.cpp
  solve/column_sweep.cpp
  solve/column_kernel_generic.cpp
  regions/regions.cpp
  regions/set_comparison.cpp
  io/csv.cpp
  io/npy.cpp
  io/run_dir.cpp
  frpi/fr_region_identification.cpp
  frpi/region_wise_improvement.cpp
  frpi/feasible_reachable_bellman.cpp
  frpi/frpi.cpp
  baselines/constraint_decay.cpp
  baselines/discounted_hj.cpp
  baselines/penalty_value.cpp
  learn/learners.cpp
  safety/layout.cpp
  safety/lidar.cpp
)
# The column sweep's kernel once per instruction set, chosen at run time
# (solve/column_sweep.h); the rest of frdp stays at the compiler's baseline (SSE2).
option(FRDP_SIMD_KERNELS "Also build the AVX2 and AVX-512 column-sweep kernels (x86-64)" ON)
if(FRDP_SIMD_KERNELS AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(frdp_core PRIVATE solve/column_kernel_avx2.cpp solve/column_kernel_avx512.cpp)
  set_source_files_properties(solve/column_kernel_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-march=x86-64-v3")
  set_source_files_properties(solve/column_kernel_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-march=x86-64-v4;-mprefer-vector-width=512")
  set_source_files_properties(solve/column_sweep.cpp PROPERTIES
    COMPILE_DEFINITIONS FRDP_X86_KERNELS)
endif()
target_include_directories(frdp_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}
  ${SUITESPARSE_INCLUDE_DIR})
# The source paths only where they are used, so that other files' compile lines (and ccache
# hits across checkouts) do not depend on where the tree lives.
set_source_files_properties(model/data_dirs.cpp PROPERTIES
  COMPILE_DEFINITIONS "FRDP_GRID_DIR=\"${FRDP_GRID_DIR}\";FRDP_MODELS_DIR=\"${PROJECT_SOURCE_DIR}/models\"")
target_link_libraries(frdp_core PUBLIC
  Eigen3::Eigen
  SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
  ${UMFPACK_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY}
  OpenMP::OpenMP_CXX
  nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus)

# frdp_check: learned regions against a run's truth (frdp check).
add_library(frdp_check STATIC check/check.cpp check/figure.cpp)
target_link_libraries(frdp_check PUBLIC frdp_core frdp_plots)
