# Built-in models: one file each, registered in registry.cpp.
target_sources(frdp_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/registry.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/acc.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/quadrotor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/frozen_lake.cpp
)
target_compile_definitions(frdp_core PRIVATE FRDP_MODELS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
