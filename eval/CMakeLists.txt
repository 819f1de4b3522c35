# SPDX-License-Identifier: MIT
# slam2d_eval: trajectory and map evaluation (relations metric, ATE/RPE, alignment, error
# statistics, loop-closure and map quality) and figures (SVG written directly, PNG by cairo). Used by tools/, tests and benchmarks;
# core never depends on it.
add_library(slam2d_eval STATIC
  src/alignment.cpp
  src/error_statistics.cpp
  src/loop_closure_quality.cpp
  src/map_quality.cpp
  src/metrics.cpp
  src/figure.cpp
  src/figure_draw.cpp
  src/figure_png.cpp
  src/figure_svg.cpp
  src/stamped_graph.cpp
  src/trajectory_errors.cpp
)
add_library(slam2d::eval ALIAS slam2d_eval)
target_include_directories(slam2d_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slam2d_eval PUBLIC slam2d_core)
# cairo draws the PNG figures (text through fontconfig); their headers are private to
# src/figure_png.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
target_link_libraries(slam2d_eval PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG)
slam2d_warnings(slam2d_eval)
