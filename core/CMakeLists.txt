# SPDX-License-Identifier: MIT
# slam2d_core: poses, scans, the pose graph, dataset I/O, occupancy grids and their images.
# Eigen is public; zlib (gzip logs), libpng (PNG images) and yaml-cpp (map_server YAML, in
# src/map_yaml_reader.cpp only) are private.
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
slam2d_add_library(core
  src/atomic_file.cpp
  src/carmen.cpp
  src/compact_scans.cpp
  src/error.cpp
  src/graph_io.cpp
  src/laser_scan.cpp
  src/line_reader.cpp
  src/map_image.cpp
  src/map_png.cpp
  src/map_yaml_reader.cpp
  src/occupancy_grid.cpp
  src/png_rows.cpp
  src/pose2.cpp
  src/pose_graph.cpp
  src/pose_lookup.cpp
  src/process_memory.cpp
  src/relations.cpp
  src/tiled_occupancy_grid.cpp
  src/rgb_image.cpp
  src/trajectory.cpp
)
slam2d_link(core PUBLIC Eigen3::Eigen PRIVATE ZLIB::ZLIB PNG::PNG yaml-cpp)
