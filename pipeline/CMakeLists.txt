# SPDX-License-Identifier: MIT
# slam2d_pipeline: wires the front end and the back end; the only library that sees both.
add_library(slam2d_pipeline STATIC
  src/input_monitor.cpp
  src/keyframe_graph.cpp
  src/local_map.cpp
  src/loop_closer.cpp
  src/loop_match.cpp
  src/map_consistency.cpp
  src/motion_model.cpp
  src/refiner.cpp
  src/slam_pipeline.cpp
  src/tracker.cpp
)
add_library(slam2d::pipeline ALIAS slam2d_pipeline)
target_include_directories(slam2d_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slam2d_pipeline PUBLIC slam2d_core slam2d_frontend slam2d_backend)
slam2d_warnings(slam2d_pipeline)
