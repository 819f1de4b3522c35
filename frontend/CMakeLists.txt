# SPDX-License-Identifier: MIT
# slam2d_frontend: scan preprocessing, KD-tree, point-to-point ICP, correlative matcher.
# Depends on slam2d_core only; nanoflann and (optionally) PCL stay inside .cpp files.
find_package(nanoflann REQUIRED)
find_package(PCL 1.10 QUIET COMPONENTS common filters)

slam2d_add_library(frontend
  src/branch_and_bound.cpp
  src/correlative_lattice.cpp
  src/correlative_matcher.cpp
  src/free_space.cpp
  src/icp.cpp
  src/icp_information.cpp
  src/icp_point_to_line.cpp
  src/kd_tree.cpp
  src/likelihood_grid.cpp
  src/point_cloud.cpp
  src/preprocess.cpp
)
slam2d_link(frontend PUBLIC slam2d_core PRIVATE nanoflann::nanoflann)

# PCL's VoxelGrid behind the same interface as the hand-written 2-D voxel filter (comparison).
if(PCL_FOUND)
  target_sources(slam2d_frontend_obj PRIVATE src/pcl_voxel_filter.cpp)
  target_compile_definitions(slam2d_frontend_obj PRIVATE SLAM2D_HAVE_PCL=1)
  target_include_directories(slam2d_frontend_obj SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  # The libraries alone (their targets' usage requirements are PCL's own include folders).
  slam2d_link(frontend PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_FILTERS_LIBRARIES})
  set_property(GLOBAL PROPERTY SLAM2D_WITH_PCL ON)
endif()
