# SPDX-License-Identifier: MIT
# slam2d_bench_backend: our GN / LM against a Ceres baseline on the public pose graphs.
# slam2d_bench_solvers: GN / LM from the file's guess and from LAGO on the shared graphs;
# slam2d_bench_large: GN on generated Manhattan worlds of 10k-300k poses (no Ceres needed);
# slam2d_make_manhattan writes such a graph as g2o.
add_library(slam2d_manhattan_world STATIC manhattan_world.cpp)
target_link_libraries(slam2d_manhattan_world PUBLIC slam2d_core)
slam2d_warnings(slam2d_manhattan_world)
add_executable(slam2d_bench_large bench_large.cpp)
target_link_libraries(slam2d_bench_large PRIVATE slam2d_manhattan_world slam2d_backend slam2d_core)
slam2d_warnings(slam2d_bench_large)
add_executable(slam2d_bench_solvers bench_solvers.cpp)
target_link_libraries(slam2d_bench_solvers PRIVATE slam2d_backend slam2d_core)
target_compile_definitions(slam2d_bench_solvers PRIVATE
  SLAM2D_DEFAULT_SHARED_DATA="${SLAM2D_DEFAULT_SHARED_DATA}")
slam2d_warnings(slam2d_bench_solvers)
add_executable(slam2d_make_manhattan make_manhattan.cpp)
target_link_libraries(slam2d_make_manhattan PRIVATE slam2d_manhattan_world slam2d_core)
slam2d_warnings(slam2d_make_manhattan)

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
