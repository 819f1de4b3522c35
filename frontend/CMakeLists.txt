# SPDX-License-Identifier: MIT
# slam2d_frontend: scan preprocessing, KD-tree, point-to-point ICP, correlative matcher.
# Depends on slam2d_core only; nanoflann stays inside .cpp files.
find_package(nanoflann REQUIRED)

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
  src/nearest_grid.cpp
  src/point_cloud.cpp
  src/preprocess.cpp
)
slam2d_link(frontend PUBLIC slam2d_core PRIVATE nanoflann::nanoflann)

