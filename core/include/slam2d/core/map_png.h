// SPDX-License-Identifier: MIT
// PNG pictures of maps for people to look at (and reading grey PNG map images).
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "slam2d/core/map_image.h"
#include "slam2d/core/rgb_image.h"

namespace slam2d {

/// A world-frame line segment (m), e.g. a loop-closure edge between two node positions.
using Segment2d = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

struct MapPngOptions {
  int scale = 1;                        ///< output pixels per map cell (1..16)
  Rgb trajectory_color{20, 90, 230};    ///< blue
  Rgb loop_closure_color{230, 30, 30};  ///< red
  Rgb unknown_color{205, 205, 205};     ///< cells never observed
};

/// Writes an RGB PNG (atomically) of `map`: known cells grey from white (free, 0) to black
/// (occupied, 100), unknown cells `unknown_color`, then the loop-closure segments and the
/// trajectory polyline (world coordinates, m) drawn over it. Geometry outside the map is
/// clipped. Throws slam2d::Error on an inconsistent map or a PNG encoding failure.
void WriteMapPng(const std::string& path, const MapImage& map,
                 const std::vector<Eigen::Vector2d>& trajectory,
                 const std::vector<Segment2d>& loop_closures = {},
                 const MapPngOptions& options = {});

/// The same picture from a map handed over row by row, written a row at a time (libpng's row
/// API): neither the map's cells nor the picture's pixels are held whole.
void WriteMapPng(const std::string& path, const MapRows& map,
                 const std::vector<Eigen::Vector2d>& trajectory,
                 const std::vector<Segment2d>& loop_closures = {},
                 const MapPngOptions& options = {});

/// A segment drawn over a map picture, in its pixels (RgbImage::DrawLine's arguments).
struct PixelLine {
  double x0, y0, x1, y1;
  Rgb color;
  int thickness = 1;
};

/// Writes the picture DrawMap draws of `map` with `lines` drawn over it in order, a row at a
/// time. Throws slam2d::Error on a bad scale, an image beyond 2e9 bytes or a PNG failure.
void WriteMapPictureRows(const std::string& path, const MapRows& map,
                         const std::vector<PixelLine>& lines, const MapPngOptions& options = {});

/// The map alone as WriteMapPng draws it, `options.scale` pixels per cell (same checks).
RgbImage DrawMap(const MapImage& map, const MapPngOptions& options = {});
/// Where world point `p` (m) falls in DrawMap's image of `map` at `scale` (pixels, x right,
/// y down, continuous as RgbImage's).
Eigen::Vector2d MapPixel(const MapImage& map, int scale, const Eigen::Vector2d& p);
Eigen::Vector2d MapPixel(const MapRows& map, int scale, const Eigen::Vector2d& p);

/// 8-bit grey image, top row first.
struct PngGray {
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;  ///< width * height
};

/// Reads any PNG converted to 8-bit grey (colour is converted, alpha composited on white);
/// throws ParseError (line 0) on a missing or corrupt file.
PngGray ReadPngGray(const std::string& path);

}  // namespace slam2d
