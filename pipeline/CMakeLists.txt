# SPDX-License-Identifier: MIT
# slam2d_pipeline: wires the front end and the back end; the only library that sees both.
# It makes sessions (slam2d_session) and localises in them.
slam2d_add_library(pipeline
  src/input_monitor.cpp
  src/keyframe_graph.cpp
  src/local_map.cpp
  src/localizer.cpp
  src/loop_closer.cpp
  src/loop_match.cpp
  src/loop_repair.cpp
  src/map_consistency.cpp
  src/motion_model.cpp
  src/refiner.cpp
  src/session_merge.cpp
  src/slam_pipeline.cpp
  src/search_region.cpp
  src/submap_cache.cpp
  src/tracker.cpp
)
target_include_directories(slam2d_pipeline_obj PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
slam2d_link(pipeline PUBLIC slam2d_core slam2d_frontend slam2d_backend slam2d_session)
