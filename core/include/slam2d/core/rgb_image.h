// SPDX-License-Identifier: MIT
// An 8-bit RGB raster with the one line rasteriser and the one PNG encoder (libpng) of slam2d:
// map pictures (map_png.h) draw on it, and evaluation figures (slam2d/eval/figure.h) embed it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <functional>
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

/// Calls `set(x, y)` for every pixel RgbImage::DrawLine sets on a `width` x `height` image, in
/// the order it sets them, before clipping (so `set` sees coordinates outside the image too).
template <class SetPixel>
void ForEachLinePixel(int width, int height, double x0, double y0, double x1, double y1,
                      int thickness, SetPixel&& set) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clamp far-away ends so the integer walk stays bounded.
  const double lim = 4.0 * std::max(width, height) + 16.0;
  auto cell = [lim](double v) { return static_cast<int>(std::floor(std::clamp(v, -lim, lim))); };
  int ax = cell(x0), ay = cell(y0);
  const int bx = cell(x1), by = cell(y1);
  const int dx = std::abs(bx - ax), dy = -std::abs(by - ay);
  const int sx = ax < bx ? 1 : -1, sy = ay < by ? 1 : -1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  int err = dx + dy;
  for (;;) {
    for (int oy = lo; oy <= hi; ++oy) {
      for (int ox = lo; ox <= hi; ++ox) set(ax + ox, ay + oy);
    }
    if (ax == bx && ay == by) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, ax += sx;
    if (e2 <= dx) err += dx, ay += sy;
  }
}

/// The image as an 8-bit RGB PNG (libpng). Throws slam2d::Error when libpng fails.
std::string EncodePng(const RgbImage& image);

/// EncodePng, written to `path` atomically.
void WritePng(const std::string& path, const RgbImage& image);

/// Writes an 8-bit RGB PNG of `width` x `height` pixels to `path` (atomically) one row at a time
/// through libpng's row API, so that the image is never held whole: `row(y, rgb)` fills row `y`
/// (0 at the top, in order) with width * 3 bytes. Throws slam2d::Error naming `path` when
/// libpng fails or the file cannot be written.
void WritePngRows(const std::string& path, int width, int height,
                  const std::function<void(int y, std::uint8_t* rgb)>& row);

}  // namespace slam2d
