// SPDX-License-Identifier: MIT
#include "slam2d/eval/plot_png.h"

#include <algorithm>
#include <limits>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {

RgbImage DrawPlot(const std::vector<PlotSeries>& series, const PlotOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > 20000 || o.height > 20000) {
    throw Error("plot size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                " is out of range (1..20000)");
  }
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (const PlotSeries& s : series) {
    for (const Eigen::Vector2d& p : s.points) {
      if (!p.allFinite()) continue;
      x_lo = std::min(x_lo, p.x());
      x_hi = std::max(x_hi, p.x());
      y_lo = std::min(y_lo, p.y());
      y_hi = std::max(y_hi, p.y());
    }
  }
  if (!(x_lo <= x_hi)) throw Error("plot: nothing to draw (no finite points)");
  if (o.zero_line) {
    y_lo = std::min(y_lo, 0.0);
    y_hi = std::max(y_hi, 0.0);
  }
  RgbImage image(o.width, o.height);
  const double inner_w = std::max(1, o.width - 2 * o.margin),
               inner_h = std::max(1, o.height - 2 * o.margin);
  const double span_x = std::max(x_hi - x_lo, 1e-9), span_y = std::max(y_hi - y_lo, 1e-9);
  double sx = inner_w / span_x, sy = inner_h / span_y;
  if (o.equal_aspect) sx = sy = std::min(sx, sy);
  // Centre the data in the frame; +0.5 puts a value on its pixel's centre.
  const double off_x = o.margin + 0.5 * (inner_w - sx * span_x) + 0.5;
  const double off_y = o.margin + 0.5 * (inner_h - sy * span_y) + 0.5;
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(off_x + (p.x() - x_lo) * sx, o.height - (off_y + (p.y() - y_lo) * sy));
  };
  const Rgb grey{160, 160, 160};
  // The frame, half a margin inside the border (pixel centres).
  const double l = o.margin / 2.0 + 0.5, r = o.width - o.margin / 2.0 - 0.5,
               t = o.margin / 2.0 + 0.5, b = o.height - o.margin / 2.0 - 0.5;
  image.DrawLine(l, t, r, t, grey);
  image.DrawLine(r, t, r, b, grey);
  image.DrawLine(r, b, l, b, grey);
  image.DrawLine(l, b, l, t, grey);
  if (o.zero_line) {
    const Eigen::Vector2d a = px({x_lo, 0.0}), c = px({x_hi, 0.0});
    image.DrawLine(a.x(), a.y(), c.x(), c.y(), grey);
  }
  for (const PlotSeries& s : series) {
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector2d a = px(s.points[i]);
      if (s.markers || i == 0) {
        image.DrawLine(a.x(), a.y(), a.x(), a.y(), s.color,
                       s.markers ? s.thickness + 2 : s.thickness);
        continue;
      }
      const Eigen::Vector2d c = px(s.points[i - 1]);
      image.DrawLine(c.x(), c.y(), a.x(), a.y(), s.color, s.thickness);
    }
  }
  return image;
}

void WritePlotPng(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& options) {
  RgbImage image = [&] {
    try {
      return DrawPlot(series, options);
    } catch (const Error& e) {
      throw Error(path + ": " + e.what());
    }
  }();
  WritePng(path, image);
}

}  // namespace slam2d
