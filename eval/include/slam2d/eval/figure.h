// SPDX-License-Identifier: MIT
// Figures a person reads: a title, axes with ticks, tick labels and axis labels, a legend,
// lines, markers or histogram bars in data units, and optionally a raster (a map) beneath.
// One description, two renderers: SVG text written here (figure_svg.cpp) and PNG through cairo
// (figure_png.cpp). Both place everything by FigureLayout, so they agree to the pixel.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "slam2d/core/rgb_image.h"

namespace slam2d {

/// One data series, in data units (m, s, counts).
struct FigureSeries {
  enum class Kind { kLine, kMarkers, kBars };
  std::string label;  ///< legend text (empty: not in the legend)
  std::vector<Eigen::Vector2d> points;
  Rgb color{0, 0, 0};
  Kind kind = Kind::kLine;
  double line_width_px = 1.5;
  double bar_width = 0.0;  ///< kBars: bar width in x units, centred on each point's x
};

/// A picture drawn beneath the series: `image` covers [x0, x0 + width] x [y0, y0 + height]
/// in data units, its top row at y0 + height.
struct FigureRaster {
  RgbImage image{1, 1};
  double x0 = 0.0, y0 = 0.0, width = 1.0, height = 1.0;
  std::string label;  ///< legend text (empty: not in the legend)
};

struct Range {
  double lo = 0.0, hi = 1.0;
};

struct Figure {
  std::string title, x_label, y_label;
  std::vector<FigureSeries> series;
  std::optional<FigureRaster> raster;
  int width = 900, height = 700;  ///< px, 200..10000
  bool equal_aspect = false;      ///< one data unit is as long on both axes (trajectories)
  bool y_from_zero = false;       ///< the y range includes 0 (errors, counts)
  std::optional<Range> x_limits, y_limits;  ///< fixed data ranges instead of the data's
};

/// Where the plot area lies (px, y down, continuous coordinates: pixel (i, j) covers
/// [i, i + 1) x [j, j + 1)) and which data range it shows.
struct FigureLayout {
  static constexpr double kLeft = 80, kRight = 24, kTop = 48, kBottom = 64;  ///< margins, px
  double left = 0, top = 0, right = 0, bottom = 0;  ///< the plot area's edges, px
  Range x, y;                                       ///< data shown at the edges
  std::vector<double> x_ticks, y_ticks;             ///< data values of the ticks

  /// Data point -> pixel: x from `left` (x.lo) to `right` (x.hi), y from `bottom` (y.lo) up to
  /// `top` (y.hi).
  Eigen::Vector2d ToPixel(const Eigen::Vector2d& p) const;
};

/// The data range (limits, else the series and raster extent padded by 4 %, then widened for
/// equal_aspect) and its ticks. Throws slam2d::Error on a bad size or nothing finite to draw.
FigureLayout LayoutFigure(const Figure& figure);

/// About `target` "nice" tick values within [lo, hi]: the multiples of the smallest step of
/// 1, 2 or 5 times a power of ten that is at least (hi - lo) / target, or of the next finer
/// such step while fewer than two multiples fall in the range.
std::vector<double> NiceTicks(double lo, double hi, int target);
/// A tick's label: as few decimals as the step between ticks needs ("0.5", "10", "-2").
std::string TickLabel(double value, double step);

/// The figure as a standalone SVG document (text as <text>, each line series as one
/// <polyline>, the raster as an embedded PNG).
std::string FigureSvg(const Figure& figure);
/// FigureSvg, written to `path` atomically.
void WriteFigureSvg(const std::string& path, const Figure& figure);
/// The figure rendered by cairo as an RGB PNG of figure.width x figure.height px, written to
/// `path` atomically.
void WriteFigurePng(const std::string& path, const Figure& figure);

/// Counts of `values` in `bins` equal bins over [min, max] (the last bin closed); a single
/// distinct value gets one bin of width 1 centred on it.
struct Histogram {
  double lo = 0.0, bin_width = 1.0;
  std::vector<std::size_t> counts;
};
Histogram ComputeHistogram(const std::vector<double>& values, int bins);

}  // namespace slam2d
