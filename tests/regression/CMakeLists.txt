# SPDX-License-Identifier: MIT
# Regression tests for hostile input: size limits and the inputs the fuzzers (fuzz/) found.
slam2d_add_tests(slam2d_regression_tests
  regression_util.h
  test_limits.cpp
  test_fuzz_findings.cpp
)
target_link_libraries(slam2d_regression_tests PRIVATE slam2d_core ZLIB::ZLIB)
if(TARGET slam2d_sim)
  target_sources(slam2d_regression_tests PRIVATE test_world_findings.cpp)
  target_link_libraries(slam2d_regression_tests PRIVATE slam2d_sim)
endif()
