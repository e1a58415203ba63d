# Included from tests/CMakeLists.txt, which defines add_frdp_test().
find_package(nlohmann_json 3 REQUIRED)
add_frdp_test(test_plots
  SOURCES test_contour.cpp
  LIBS frdp_plots nlohmann_json::nlohmann_json
  LABELS plots)
