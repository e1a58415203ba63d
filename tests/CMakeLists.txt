# add_frdp_test(NAME SOURCES... [LIBS libs...] [LABELS labels...])
# One GoogleTest executable per call; every test case becomes a CTest test.
function(add_frdp_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FRDP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FRDP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRDP_BINARY="$<TARGET_FILE:frdp>")
  if(T_LABELS)
    gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(plots)

add_frdp_test(test_grid SOURCES test_grid.cpp LIBS frdp_core)
# A python3 with NumPy (Debian's python3-numpy, installed by scripts/setup.sh) judges the .npy
# corpus and runs the script tests: the package's interpreter when one was found, else
# Debian's. (FRDP_PYTHON is the option that builds the package.)
if(Python_EXECUTABLE)
  set(FRDP_TEST_PYTHON ${Python_EXECUTABLE} CACHE FILEPATH "Python with NumPy for the tests")
else()
  set(FRDP_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with NumPy for the tests")
endif()
add_frdp_test(test_io SOURCES test_io.cpp LIBS frdp_core)
# The include layering of src/README.md.
add_test(NAME Layers.NoFolderIncludesALayerAboveIt
         COMMAND ${FRDP_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_io PRIVATE FRDP_PYTHON="${FRDP_TEST_PYTHON}")
add_frdp_test(test_models SOURCES test_models.cpp LIBS frdp_core)
add_frdp_test(test_solver SOURCES test_solver.cpp LIBS frdp_core)
add_frdp_test(test_column_sweep SOURCES test_column_sweep.cpp LIBS frdp_core)
add_frdp_test(test_memory SOURCES test_memory.cpp LIBS frdp_core)
add_frdp_test(test_precision SOURCES test_precision.cpp LIBS frdp_core)
add_frdp_test(test_successors SOURCES test_successors.cpp LIBS frdp_core)
add_frdp_test(test_goal_nodes SOURCES test_goal_nodes.cpp LIBS frdp_verify frdp_core)
add_frdp_test(test_hold SOURCES test_hold.cpp LIBS frdp_verify frdp_core nlohmann_json::nlohmann_json)
add_dependencies(test_hold frdp)
add_frdp_test(test_hover_box SOURCES test_hover_box.cpp LIBS frdp_core)
add_frdp_test(test_cli SOURCES test_cli.cpp LIBS frdp_core nlohmann_json::nlohmann_json)
add_dependencies(test_cli frdp)
add_frdp_test(test_bad_input SOURCES test_bad_input.cpp LIBS frdp_core nlohmann_json::nlohmann_json)
add_dependencies(test_bad_input frdp)
add_frdp_test(test_run_dir SOURCES test_run_dir.cpp LIBS frdp_core)
add_dependencies(test_run_dir frdp)
add_frdp_test(test_check SOURCES test_check.cpp LIBS frdp_check nlohmann_json::nlohmann_json)
add_dependencies(test_check frdp)
add_frdp_test(test_verify SOURCES test_verify.cpp LIBS frdp_verify frdp_core)
add_frdp_test(test_verify_exact SOURCES test_verify_exact.cpp LIBS frdp_verify frdp_core)
add_frdp_test(test_verify_inputs SOURCES test_verify_inputs.cpp LIBS frdp_core
              nlohmann_json::nlohmann_json)
add_dependencies(test_verify_inputs frdp)
add_frdp_test(test_control SOURCES test_control.cpp LIBS frdp_core)
# frdp verify's checks of a --semantics sound run's bracket (verify/sound_checks.cpp).
add_frdp_test(test_verify_sound SOURCES test_verify_sound.cpp LIBS frdp_verify frdp_core
              nlohmann_json::nlohmann_json)
add_dependencies(test_verify_sound frdp)
add_frdp_test(test_witness SOURCES test_witness.cpp LIBS frdp_verify frdp_core)
add_frdp_test(test_stencils SOURCES test_stencils.cpp LIBS frdp_verify frdp_core)
add_frdp_test(test_cells SOURCES test_cells.cpp LIBS frdp_core)
add_frdp_test(test_verify_long SOURCES test_verify_long.cpp LIBS frdp_verify frdp_core LABELS long)
add_frdp_test(test_frpi SOURCES test_frpi.cpp LIBS frdp_analysis)
add_frdp_test(test_file_model SOURCES test_file_model.cpp LIBS frdp_core)
add_frdp_test(test_interval_program SOURCES test_interval_program.cpp LIBS frdp_core)
# The correctly rounded bounds of interval.h against MPFR at 200 bits.
add_frdp_test(test_interval SOURCES test_interval.cpp LIBS frdp_core ${MPFR_LIBRARY} ${GMP_LIBRARY})
target_include_directories(test_interval PRIVATE ${MPFR_INCLUDE_DIR})
add_frdp_test(test_model_file_definitions SOURCES test_model_file_definitions.cpp LIBS frdp_core)
add_frdp_test(test_simulate SOURCES test_simulate.cpp LIBS frdp_core nlohmann_json::nlohmann_json)
add_dependencies(test_simulate frdp)
add_frdp_test(test_between_samples SOURCES test_between_samples.cpp LIBS frdp_core
              nlohmann_json::nlohmann_json)
add_dependencies(test_between_samples frdp)
# The sound semantics (src/sound/); acc-fine's bracket against the exact set is long.
add_frdp_test(test_sound SOURCES test_sound.cpp LIBS frdp_core frdp_verify nlohmann_json::nlohmann_json)
add_dependencies(test_sound frdp)
add_frdp_test(test_sound_predecessors SOURCES test_sound_predecessors.cpp LIBS frdp_core)
add_frdp_test(test_sound_long SOURCES test_sound.cpp LIBS frdp_core frdp_verify
              nlohmann_json::nlohmann_json LABELS long)
target_compile_definitions(test_sound_long PRIVATE FRDP_SOUND_LONG)
add_frdp_test(test_warm_start SOURCES test_warm_start.cpp LIBS frdp_analysis)
add_frdp_test(test_graded_grid SOURCES test_graded_grid.cpp LIBS frdp_analysis frdp_verify)
add_frdp_test(test_safety SOURCES test_safety.cpp LIBS frdp_analysis)
add_dependencies(test_safety frdp)
# frdp layout against Safety-Gymnasium's placement procedure re-written on numpy's RandomState.
add_test(NAME SafetyLayout.EqualsTheNumpyReference
         COMMAND ${FRDP_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/safety_layout_reference.py
                 $<TARGET_FILE:frdp> ${CMAKE_CURRENT_BINARY_DIR}/safety_layouts)

# The Python package's pytest suite against the CLI's outputs on the same runs.
if(FRDP_BUILD_PYTHON)
  add_test(NAME Python.PackageAgreesWithTheCommandLine
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(Python.PackageAgreesWithTheCommandLine PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FRDP_BIN=$<TARGET_FILE:frdp>;FRDP_SOURCE_DIR=${PROJECT_SOURCE_DIR};FRDP_DATA_DIR=${FRDP_DATA_DIR}"
    TIMEOUT 900)
endif()

# The distributed solve, when frdp-mpi is built (FRDP_MPI); its mpirun cases skip where
# mpirun is not installed.
if(TARGET frdp-mpi)
  add_frdp_test(test_distributed SOURCES test_distributed.cpp
                LIBS frdp_distributed nlohmann_json::nlohmann_json)
  target_compile_definitions(test_distributed PRIVATE FRDP_MPI_BINARY="$<TARGET_FILE:frdp-mpi>")
  add_dependencies(test_distributed frdp frdp-mpi)
endif()
