# The frdp command line: one file per subcommand group.
add_executable(frdp
  main.cpp
  problem.cpp
  cmd_solve.cpp
  cmd_list.cpp
  cmd_frpi.cpp
)
target_include_directories(frdp PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(frdp PRIVATE frdp_core CLI11::CLI11)
