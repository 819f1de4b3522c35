# SPDX-License-Identifier: MIT
# slam2d_bench_backend: our GN / LM against a Ceres baseline on the public pose graphs.
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  message(STATUS "Ceres not found: slam2d_bench_backend is not built")
  return()
endif()
add_executable(slam2d_bench_backend bench_backend.cpp ceres_baseline.cpp)
target_link_libraries(slam2d_bench_backend PRIVATE slam2d_backend slam2d_core Ceres::ceres)
target_compile_definitions(slam2d_bench_backend PRIVATE
  SLAM2D_DEFAULT_SHARED_DATA="${SLAM2D_DEFAULT_SHARED_DATA}")
slam2d_warnings(slam2d_bench_backend)
