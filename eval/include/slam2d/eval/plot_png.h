// SPDX-License-Identifier: MIT
// A minimal raster plot: polylines in world coordinates drawn on an RgbImage, saved as PNG.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "slam2d/core/rgb_image.h"

namespace slam2d {

/// One polyline of a plot, in world units.
struct PlotSeries {
  std::vector<Eigen::Vector2d> points;
  Rgb color{0, 0, 0};
  int thickness = 1;
  /// Draw a dot at each point instead of joining them.
  bool markers = false;
};

struct PlotOptions {
  int width = 1000;          ///< px, 1..20000
  int height = 800;          ///< px, 1..20000
  int margin = 30;           ///< px around the data
  bool equal_aspect = true;  ///< same scale on both axes (trajectories); false for x = time
  bool zero_line = false;    ///< draw the y = 0 line (grey)
};

/// Fits all series into the image (y up), draws a frame and the polylines. Throws
/// slam2d::Error when there is nothing to draw or the size is out of range.
RgbImage DrawPlot(const std::vector<PlotSeries>& series, const PlotOptions& options = {});

/// DrawPlot, written to `path` atomically as PNG.
void WritePlotPng(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& options = {});

}  // namespace slam2d
