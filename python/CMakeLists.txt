# frdp's Python package: the pybind11 module frdp._core over frdp_analysis, and the pure
# Python package python/frdp/, assembled in ${CMAKE_BINARY_DIR}/python/frdp so that
# PYTHONPATH=build/python imports it from the build tree (docs/python.md).
pybind11_add_module(_core MODULE src/bindings.cpp src/bindings_run.cpp
                    src/bindings_control.cpp src/run_object.cpp)
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(_core PRIVATE frdp_analysis)
set(FRDP_PY_DIR ${CMAKE_BINARY_DIR}/python/frdp)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FRDP_PY_DIR})
file(GLOB FRDP_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/frdp/*.py)
foreach(f ${FRDP_PY_SOURCES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${FRDP_PY_DIR}/${name} COPYONLY)
endforeach()
