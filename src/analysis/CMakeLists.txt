# frdp_analysis: the pipelines behind the frdp subcommands, each returning a report struct
# that a writer turns into a run directory. Above frdp_core; the command line sits on top.
add_library(frdp_analysis STATIC
  frpi_run.cpp
  learn_run.cpp
  ${PROJECT_SOURCE_DIR}/src/cli/problem.cpp
)
target_include_directories(frdp_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frdp_analysis PUBLIC frdp_core CLI11::CLI11)
