# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_pipeline_tests
  test_input_monitor.cpp
  test_keyframe_graph.cpp
  test_loop_closer.cpp
  test_loop_repair.cpp
  test_motion_model.cpp
  test_search_region.cpp
  test_pipeline_sim.cpp
  test_pipeline_degraded.cpp
  test_tracker.cpp
  test_large_world.cpp
  test_map_consistency.cpp
  test_pipeline_without_odometry.cpp
  test_localizer.cpp
  test_session_merge.cpp
  test_session_resume.cpp
)
target_include_directories(slam2d_pipeline_tests PRIVATE ${PROJECT_SOURCE_DIR}/pipeline/src
                                                         ${PROJECT_SOURCE_DIR}/tests/frontend)
target_link_libraries(slam2d_pipeline_tests PRIVATE slam2d_pipeline slam2d_sim slam2d_eval)
