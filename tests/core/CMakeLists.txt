# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_core_tests
  test_bad_input.cpp
  test_bearing.cpp
  test_io_roundtrip.cpp
  test_pose2.cpp
  test_pose_graph.cpp
  test_process_memory.cpp
  test_rgb_image.cpp
  test_shared_datasets.cpp
  test_map_grid.cpp
  test_map_image.cpp
  test_map_rows.cpp
  test_tiled_grid.cpp
)
target_link_libraries(slam2d_core_tests PRIVATE slam2d_core)
# test_map_rows.cpp decodes the PNGs it writes with libpng.
find_package(PNG REQUIRED)
target_link_libraries(slam2d_core_tests PRIVATE PNG::PNG)
