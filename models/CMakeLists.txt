# Built-in models: one file each, registered in registry.cpp.
target_sources(frdp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/acc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/quadrotor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frozen_lake.cpp
)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/frozen_lake.cpp TARGET_DIRECTORY frdp_core PROPERTIES
  COMPILE_DEFINITIONS FRDP_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
