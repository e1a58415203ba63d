# frdp_analysis: one pipeline per command (solve, frpi, learn, check, verify, plot), each
# returning a report struct that a writer turns into a run directory; the command line
# (src/cli/) only parses flags, calls them and prints.
add_library(frdp_analysis STATIC
  problem.cpp
  run_record.cpp
  run_json.cpp
  figures.cpp
  contours.cpp
  solve_run.cpp
  sound_run.cpp
  warm_start.cpp
  frpi_run.cpp
  learn_run.cpp
  check_run.cpp
  bracket_check.cpp
  verify_run.cpp
  simulate_run.cpp
  plot_run.cpp
  safety_run.cpp
)
target_include_directories(frdp_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frdp_analysis PUBLIC frdp_core frdp_plots frdp_check frdp_verify)
