# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_frontend_tests
  test_correlative_matcher.cpp
  test_free_space.cpp
  test_icp.cpp
  test_icp_intel.cpp
  test_icp_point_to_line.cpp
  test_kd_tree.cpp
  test_preprocess.cpp
)
target_link_libraries(slam2d_frontend_tests PRIVATE slam2d_frontend)
