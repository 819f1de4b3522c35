// SPDX-License-Identifier: MIT
// What a figure is drawn with: the few primitives DrawFigure uses, in pixels (y down). The SVG
// writer and the cairo renderer each implement them, so both draw the same figure.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "slam2d/eval/figure.h"

namespace slam2d::figure_detail {

enum class Anchor { kStart, kMiddle, kEnd };

struct Box {
  double x = 0, y = 0, w = 0, h = 0;
};

class Canvas {
 public:
  virtual ~Canvas() = default;
  /// Everything drawn until EndClip is clipped to `box`.
  virtual void BeginClip(const Box& box) = 0;
  virtual void EndClip() = 0;
  virtual void Rect(const Box& box, const Rgb* fill, const Rgb* stroke, double width) = 0;
  virtual void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& color,
                    double width) = 0;
  virtual void Polyline(const std::vector<Eigen::Vector2d>& points, const Rgb& color,
                        double width) = 0;
  virtual void Circle(const Eigen::Vector2d& centre, double radius, const Rgb& fill) = 0;
  /// `size` px; the baseline's anchor point at (x, y); `vertical` reads bottom to top.
  virtual void Text(const std::string& text, double x, double y, double size, Anchor anchor,
                    bool bold, bool vertical, const Rgb& color) = 0;
  /// `image` stretched over `box`, nearest neighbour.
  virtual void Image(const RgbImage& image, const Box& box) = 0;
};

/// Draws `figure` (laid out as `layout`) on `canvas`: background, raster, grid, series, axes,
/// ticks and their labels, axis labels, title and legend.
void DrawFigure(const Figure& figure, const FigureLayout& layout, Canvas& canvas);

/// The width DrawFigure reserves for `text` at `size` px (for the legend box).
double TextWidth(const std::string& text, double size);

}  // namespace slam2d::figure_detail
