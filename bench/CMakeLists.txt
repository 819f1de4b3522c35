# SPDX-License-Identifier: MIT
# Benchmarks: each compares slam2d against a baseline in the same run (PCL ICP, Ceres).
set(SLAM2D_DEFAULT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
foreach(dir icp backend pipeline robustness)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
