# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_eval_tests
  test_loop_closure_quality.cpp
  test_map_grid_quality.cpp
  test_map_quality.cpp
  test_metrics.cpp
  test_metrics_ate.cpp
  test_metrics_data.cpp
  test_metrics_plot.cpp
  test_stamped_graph.cpp
)
target_link_libraries(slam2d_eval_tests PRIVATE slam2d_eval slam2d_core ZLIB::ZLIB)
