// SPDX-License-Identifier: MIT
// PNG output through libpng's simplified API (no setjmp in our code).
#include "slam2d/core/map_png.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

struct RgbCanvas {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // top row first

  void Put(int x, int y, const Rgb& c) {
    if (x < 0 || y < 0 || x >= width || y >= height) return;
    std::memcpy(&rgb[(static_cast<std::size_t>(y) * width + x) * 3], c.data(), 3);
  }
  /// Bresenham line, 2 pixels thick when the canvas is scaled up.
  void Line(double x0, double y0, double x1, double y1, const Rgb& c, int thickness) {
    // Clip far-away coordinates so the integer walk stays bounded.
    const double lim = 4.0 * std::max(width, height) + 16.0;
    if (!std::isfinite(x0 + y0 + x1 + y1)) return;
    x0 = std::clamp(x0, -lim, lim), y0 = std::clamp(y0, -lim, lim);
    x1 = std::clamp(x1, -lim, lim), y1 = std::clamp(y1, -lim, lim);
    int ax = static_cast<int>(std::floor(x0)), ay = static_cast<int>(std::floor(y0));
    const int bx = static_cast<int>(std::floor(x1)), by = static_cast<int>(std::floor(y1));
    const int dx = std::abs(bx - ax), dy = -std::abs(by - ay);
    const int sx = ax < bx ? 1 : -1, sy = ay < by ? 1 : -1;
    int err = dx + dy;
    for (;;) {
      for (int ty = 0; ty < thickness; ++ty) {
        for (int tx = 0; tx < thickness; ++tx) Put(ax + tx, ay + ty, c);
      }
      if (ax == bx && ay == by) break;
      const int e2 = 2 * err;
      if (e2 >= dy) err += dy, ax += sx;
      if (e2 <= dx) err += dx, ay += sy;
    }
  }
};

}  // namespace

void WriteMapPng(const std::string& path, const MapImage& map,
                 const std::vector<Eigen::Vector2d>& trajectory,
                 const std::vector<Segment2d>& loop_closures, const MapPngOptions& options) {
  if (map.width <= 0 || map.height <= 0 ||
      map.cells.size() != static_cast<std::size_t>(map.width) * map.height) {
    throw Error("WriteMapPng: map size does not match its cells");
  }
  if (options.scale < 1 || options.scale > 16) throw Error("WriteMapPng: scale must be 1..16");
  const int s = options.scale;
  if (static_cast<double>(map.width) * s * map.height * s * 3 > 2e9) {
    throw Error("WriteMapPng: image of " + std::to_string(map.width * s) + " x " +
                std::to_string(map.height * s) + " pixels is too large");
  }
  RgbCanvas canvas{map.width * s, map.height * s, {}};
  canvas.rgb.resize(static_cast<std::size_t>(canvas.width) * canvas.height * 3);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const int v = map.at(col, row);
      Rgb c = options.unknown_color;
      if (v >= 0 && v <= 100) {
        const auto g = static_cast<std::uint8_t>(255 - (v * 255 + 50) / 100);
        c = {g, g, g};
      }
      const int y0 = (map.height - 1 - row) * s;
      for (int dy = 0; dy < s; ++dy) {
        for (int dx = 0; dx < s; ++dx) canvas.Put(col * s + dx, y0 + dy, c);
      }
    }
  }
  // World (m) -> pixel coordinates (x right, y down).
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d((p.x() - map.origin.x()) / map.resolution * s,
                           canvas.height - (p.y() - map.origin.y()) / map.resolution * s);
  };
  const int thickness = s >= 3 ? 2 : 1;
  for (const auto& [a, b] : loop_closures) {
    const Eigen::Vector2d pa = px(a), pb = px(b);
    canvas.Line(pa.x(), pa.y(), pb.x(), pb.y(), options.loop_closure_color, 1);
  }
  for (std::size_t i = 0; i + 1 < trajectory.size(); ++i) {
    const Eigen::Vector2d pa = px(trajectory[i]), pb = px(trajectory[i + 1]);
    canvas.Line(pa.x(), pa.y(), pb.x(), pb.y(), options.trajectory_color, thickness);
  }
  if (trajectory.size() == 1) {
    const Eigen::Vector2d p = px(trajectory[0]);
    canvas.Line(p.x(), p.y(), p.x(), p.y(), options.trajectory_color, thickness);
  }

  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(canvas.width);
  image.height = static_cast<png_uint_32>(canvas.height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t bytes = 0;
  if (!png_image_write_to_memory(&image, nullptr, &bytes, 0, canvas.rgb.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw Error("WriteMapPng: " + path + ": libpng: " + msg);
  }
  std::string out(bytes, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &bytes, 0, canvas.rgb.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw Error("WriteMapPng: " + path + ": libpng: " + msg);
  }
  out.resize(bytes);
  WriteBytesAtomically(path, out);
}

PngGray ReadPngGray(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw ParseError(path, 0, "cannot read PNG: " + msg);
  }
  if (image.width > 1'000'000 || image.height > 1'000'000 ||
      static_cast<double>(image.width) * image.height > 4e9) {
    png_image_free(&image);
    throw ParseError(path, 0, "PNG too large");
  }
  image.format = PNG_FORMAT_GRAY;  // colour -> grey, alpha composited on the background
  PngGray out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  png_color white{255, 255, 255};
  if (!png_image_finish_read(&image, &white, out.pixels.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw ParseError(path, 0, "corrupt PNG: " + msg);
  }
  return out;
}

}  // namespace slam2d
