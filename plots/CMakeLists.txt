# Contours (CGAL, confined to contour.cpp) and SVG figures.
find_package(CGAL REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(frdp_plots STATIC
  contour.cpp
  contour_util.cpp)
target_include_directories(frdp_plots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_features(frdp_plots PUBLIC cxx_std_20)
target_link_libraries(frdp_plots PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json)
