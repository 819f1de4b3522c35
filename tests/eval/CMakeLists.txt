# SPDX-License-Identifier: MIT
find_package(tinyxml2 REQUIRED)  # the figure tests parse the SVG
slam2d_add_tests(slam2d_eval_tests
  test_figure.cpp
  test_figure_render.cpp
  test_loop_closure_quality.cpp
  test_map_grid_quality.cpp
  test_map_quality.cpp
  test_metrics.cpp
  test_metrics_ate.cpp
  test_metrics_data.cpp
  test_stamped_graph.cpp
)
target_link_libraries(slam2d_eval_tests PRIVATE slam2d_eval slam2d_core ZLIB::ZLIB tinyxml2::tinyxml2)
