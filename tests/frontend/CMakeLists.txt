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

# pcl::VoxelGrid, the oracle of the voxel filter's test (the libraries do not use PCL).
find_package(PCL 1.10 QUIET COMPONENTS common filters)
if(PCL_FOUND)
  target_sources(slam2d_frontend_tests PRIVATE pcl_voxel_grid.cpp)
  target_compile_definitions(slam2d_frontend_tests PRIVATE SLAM2D_TEST_WITH_PCL=1)
  target_include_directories(slam2d_frontend_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_link_libraries(slam2d_frontend_tests PRIVATE ${PCL_COMMON_LIBRARIES}
                                                      ${PCL_FILTERS_LIBRARIES})
else()
  message(STATUS "tests/frontend: PCL not found, VoxelDownsample.AgreesWithPclVoxelGrid left out")
endif()
