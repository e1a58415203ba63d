# Independent checks of results (frdp verify): certified intervals, residuals, closed-loop
# simulation, exact ACC conditions and exact rational solutions of tabular models.
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_path(GMP_INCLUDE_DIR gmpxx.h REQUIRED)

add_library(frdp_verify STATIC
  checks.cpp
  simulate.cpp
  acc_exact.cpp
  exact_tabular.cpp
  run_verify.cpp
  solution_checks.cpp
  acc_checks.cpp
  simulation_checks.cpp
  sound_checks.cpp
  witness.cpp
)
target_include_directories(frdp_verify PUBLIC ${PROJECT_SOURCE_DIR} ${GMP_INCLUDE_DIR})
target_link_libraries(frdp_verify PUBLIC frdp_core ${GMPXX_LIBRARY} ${GMP_LIBRARY})
