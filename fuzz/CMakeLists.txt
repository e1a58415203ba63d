# Fuzz targets, one per parser, in libFuzzer's form (LLVMFuzzerTestOneInput), with seed
# corpora in corpus/<name>/.
#  - Default build: each target links replay_main.cpp and runs in the default test suite as
#    a short smoke test over its corpus plus seeded mutations (label `fuzz`).
#  - Campaigns: configure a separate build with clang and -DFRDP_FUZZ=ON (which implies
#    FRDP_SANITIZE: ASan + UBSan) and run a target under libFuzzer, e.g.
#      CC=clang CXX=clang++ cmake -S . -B build-fuzz -DFRDP_FUZZ=ON -DFRDP_BUILD_TESTS=OFF
#      cmake --build build-fuzz --target fuzz_npy
#      build-fuzz/fuzz/fuzz_npy -max_total_time=600 fuzz/corpus/npy
function(add_frdp_fuzzer name)
  cmake_parse_arguments(F "" "CORPUS;MUTATIONS" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(FRDP_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${name} PRIVATE replay_main.cpp)
    if(FRDP_BUILD_TESTS)
      add_test(NAME fuzz_smoke.${name}
               COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_CORPUS}
                       --mutations ${F_MUTATIONS} --seed 1
               WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
      set_tests_properties(fuzz_smoke.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
    endif()
  endif()
endfunction()

add_frdp_fuzzer(fuzz_npy SOURCES fuzz_npy.cpp LIBS frdp_core CORPUS npy MUTATIONS 20000)
add_frdp_fuzzer(fuzz_grid SOURCES fuzz_grid.cpp LIBS frdp_core CORPUS grid MUTATIONS 5000)
add_frdp_fuzzer(fuzz_model_file SOURCES fuzz_model_file.cpp LIBS frdp_core CORPUS model_file
                MUTATIONS 20000)
add_frdp_fuzzer(fuzz_config SOURCES fuzz_config.cpp LIBS frdp_analysis CORPUS config
                MUTATIONS 2000)
add_frdp_fuzzer(fuzz_check_csv SOURCES fuzz_check_csv.cpp LIBS frdp_check CORPUS check_csv
                MUTATIONS 3000)
add_frdp_fuzzer(fuzz_result_json SOURCES fuzz_result_json.cpp LIBS frdp_analysis
                CORPUS result_json MUTATIONS 4000)
