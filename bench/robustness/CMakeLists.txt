# SPDX-License-Identifier: MIT
# slam2d_bench_robustness: false loop closures injected into public pose graphs, optimised
# with and without the backend's robust kernels; error to ground truth.
if(NOT TARGET slam2d_backend)
  return()
endif()
add_executable(slam2d_bench_robustness bench_robustness.cpp false_closures.cpp)
target_link_libraries(slam2d_bench_robustness PRIVATE slam2d_backend slam2d_eval slam2d_core)
target_compile_definitions(slam2d_bench_robustness PRIVATE
  SLAM2D_DEFAULT_SHARED_DATA="${SLAM2D_DEFAULT_SHARED_DATA}"
  SLAM2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# With the pipeline built, false closures also go into slam2d's own graph of a simulated log.
if(TARGET slam2d_pipeline)
  target_link_libraries(slam2d_bench_robustness PRIVATE slam2d_pipeline)
  target_compile_definitions(slam2d_bench_robustness PRIVATE SLAM2D_HAVE_PIPELINE)
endif()
slam2d_warnings(slam2d_bench_robustness)
# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string concatenation (GCC bug
# 105329) at -O2; it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(slam2d_bench_robustness PRIVATE -Wno-restrict)
endif()
