# SPDX-License-Identifier: MIT
# slam2d's ICP against pcl::IterativeClosestPoint on the same scan pairs, in one run.
find_package(PCL 1.10 QUIET COMPONENTS common filters kdtree search registration)
if(NOT PCL_FOUND)
  message(STATUS "bench/icp: PCL not found, slam2d_bench_icp not built")
  return()
endif()
add_executable(slam2d_bench_icp bench_icp.cpp pcl_icp.cpp
                                ${PROJECT_SOURCE_DIR}/tests/frontend/pcl_voxel_grid.cpp)
target_include_directories(slam2d_bench_icp PRIVATE ${PROJECT_SOURCE_DIR}/tests/frontend)
target_include_directories(slam2d_bench_icp SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(slam2d_bench_icp PRIVATE slam2d_frontend slam2d_core ${PCL_LIBRARIES})
target_compile_definitions(slam2d_bench_icp PRIVATE
  SLAM2D_DEFAULT_SHARED_DATA="${SLAM2D_DEFAULT_SHARED_DATA}")
slam2d_warnings(slam2d_bench_icp)
# GCC 12's middle-end -Warray-bounds fires inside PCL's SVD estimation (Eigen SSE loads) when
# instantiated here; SYSTEM includes cannot silence middle-end warnings.
set_source_files_properties(pcl_icp.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
