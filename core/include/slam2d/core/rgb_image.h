// SPDX-License-Identifier: MIT
// An 8-bit RGB raster with the one line rasteriser and the one PNG encoder (libpng) of slam2d:
// map pictures (map_png.h) draw on it, and evaluation figures (slam2d/eval/figure.h) embed it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace slam2d {

using Rgb = std::array<std::uint8_t, 3>;

/// An RGB image, row 0 at the top. Pixel coordinates are continuous: pixel (x, y) covers
/// [x, x + 1) x [y, y + 1), so its centre is (x + 0.5, y + 0.5).
class RgbImage {
 public:
  /// Throws slam2d::Error unless width, height >= 1 and the pixels take at most 2e9 bytes.
  RgbImage(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  /// Sets a pixel; coordinates outside the image are ignored.
  void Set(int x, int y, const Rgb& c);
  /// The pixel at (x, y), which must lie inside the image.
  Rgb at(int x, int y) const;
  /// Draws the segment from the pixel containing (x0, y0) to the one containing (x1, y1)
  /// (Bresenham) with a square pen `thickness` pixels wide, which covers the pixels from
  /// -(thickness - 1) / 2 to thickness / 2 around each step (so 1 and 2 extend right and down).
  /// Parts outside the image are clipped; a segment with a non-finite end is not drawn.
  void DrawLine(double x0, double y0, double x1, double y1, const Rgb& c, int thickness = 1);
  /// width * height * 3 bytes, top row first.
  const std::vector<std::uint8_t>& pixels() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

/// The image as an 8-bit RGB PNG (libpng). Throws slam2d::Error when libpng fails.
std::string EncodePng(const RgbImage& image);

/// EncodePng, written to `path` atomically.
void WritePng(const std::string& path, const RgbImage& image);

}  // namespace slam2d
