# SPDX-License-Identifier: MIT
# slam2d_eval: trajectory and map evaluation (relations metric, ATE/RPE, alignment, error
# statistics, loop-closure and map quality) and figures (SVG written directly, PNG by cairo). Used by tools/, tests and benchmarks;
# core never depends on it.
slam2d_add_library(eval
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
# cairo draws the PNG figures (text through fontconfig); their headers are private to
# src/figure_png.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
slam2d_link(eval PUBLIC slam2d_core PRIVATE PkgConfig::CAIRO PkgConfig::FONTCONFIG)
