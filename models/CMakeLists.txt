# Built-in models: one file each, registered in registry.cpp. file_model/ reads models from
# TOML files (models/examples/), with expressions compiled by muparser.
find_package(muparser REQUIRED)
# MPFR (libmpfr-dev, over GMP): the sound mode's correctly rounded bounds of the
# transcendental functions (file_model/interval.cpp only).
find_path(MPFR_INCLUDE_DIR mpfr.h REQUIRED)
find_library(MPFR_LIBRARY mpfr REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
target_sources(frdp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/acc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/quadrotor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frozen_lake.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/array_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/expression_check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/warnings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/expression_evaluator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/file_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/interval.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_model/interval_program.cpp
)
target_link_libraries(frdp_core PUBLIC muparser::muparser)
target_include_directories(frdp_core PRIVATE ${MPFR_INCLUDE_DIR})
target_link_libraries(frdp_core PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
