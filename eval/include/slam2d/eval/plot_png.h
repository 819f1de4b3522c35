// SPDX-License-Identifier: MIT
// A minimal raster plot: polylines in world coordinates drawn into an RGB image, saved as PNG.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace slam2d {

struct PlotColor {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// An RGB image, row 0 at the top.
class PlotImage {
 public:
  PlotImage(int width, int height, PlotColor background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  /// Sets a pixel; coordinates outside the image are ignored.
  void Set(int x, int y, PlotColor c);
  PlotColor at(int x, int y) const;
  /// Draws a segment between pixel centres (Bresenham), `thickness` pixels wide (square pen).
  void DrawLine(double x0, double y0, double x1, double y1, PlotColor c, int thickness = 1);
  const std::vector<std::uint8_t>& pixels() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

/// Encodes an 8-bit RGB PNG (colour type 2, no interlace, filter 0, zlib deflate). Throws
/// slam2d::Error on a size mismatch or a zlib failure.
std::string EncodePlotPng(const PlotImage& image);

/// One polyline of a plot, in world units.
struct PlotSeries {
  std::vector<Eigen::Vector2d> points;
  PlotColor color;
  int thickness = 1;
  /// Draw a dot at each point instead of joining them.
  bool markers = false;
};

struct PlotOptions {
  int width = 1000;          ///< px
  int height = 800;          ///< px
  int margin = 30;           ///< px around the data
  bool equal_aspect = true;  ///< same scale on both axes (trajectories); false for x = time
  bool zero_line = false;    ///< draw the y = 0 line (grey)
};

/// Fits all series into the image (y up), draws a frame and the polylines, writes `path`
/// atomically as PNG. Throws slam2d::Error when there is nothing to draw.
void WritePlotPng(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& options = {});

}  // namespace slam2d
