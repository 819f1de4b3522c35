// SPDX-License-Identifier: MIT
// Map pictures drawn on an RgbImage, and grey PNG map images read through libpng's simplified
// API (no setjmp in our code).
#include "slam2d/core/map_png.h"

#include <png.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {

namespace {

/// Grey from white (free, 0) to black (occupied, 100); unknown otherwise.
Rgb CellColor(int v, const MapPngOptions& options) {
  if (v < 0 || v > 100) return options.unknown_color;
  const auto g = static_cast<std::uint8_t>(255 - (v * 255 + 50) / 100);
  return {g, g, g};
}

template <class Map>
Eigen::Vector2d PixelOf(const Map& map, int scale, const Eigen::Vector2d& p) {
  return {(p.x() - map.origin.x()) / map.resolution * scale,
          map.height * scale - (p.y() - map.origin.y()) / map.resolution * scale};
}

/// A pixel a line sets, in drawing order within its row.
struct OverlayPixel {
  int y, x;
  Rgb color;
};

}  // namespace

RgbImage DrawMap(const MapImage& map, const MapPngOptions& options) {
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
  RgbImage canvas(map.width * s, map.height * s);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const Rgb c = CellColor(map.at(col, row), options);
      const int y0 = (map.height - 1 - row) * s;
      for (int dy = 0; dy < s; ++dy) {
        for (int dx = 0; dx < s; ++dx) canvas.Set(col * s + dx, y0 + dy, c);
      }
    }
  }
  return canvas;
}

Eigen::Vector2d MapPixel(const MapImage& map, int scale, const Eigen::Vector2d& p) {
  return PixelOf(map, scale, p);
}

Eigen::Vector2d MapPixel(const MapRows& map, int scale, const Eigen::Vector2d& p) {
  return PixelOf(map, scale, p);
}

void WriteMapPictureRows(const std::string& path, const MapRows& map,
                         const std::vector<PixelLine>& lines, const MapPngOptions& options) {
  if (map.width <= 0 || map.height <= 0 || !map.fill) throw Error("WriteMapPng: empty map");
  if (options.scale < 1 || options.scale > 16) throw Error("WriteMapPng: scale must be 1..16");
  const int s = options.scale;
  if (static_cast<double>(map.width) * s * map.height * s * 3 > 2e9) {
    throw Error("WriteMapPng: image of " + std::to_string(map.width * s) + " x " +
                std::to_string(map.height * s) + " pixels is too large");
  }
  const int w = map.width * s, h = map.height * s;
  // The lines' pixels, kept in drawing order within each row: a later one overwrites.
  std::vector<OverlayPixel> overlay;
  for (const PixelLine& l : lines) {
    ForEachLinePixel(w, h, l.x0, l.y0, l.x1, l.y1, l.thickness, [&](int x, int y) {
      if (x >= 0 && y >= 0 && x < w && y < h) overlay.push_back({y, x, l.color});
    });
  }
  std::stable_sort(overlay.begin(), overlay.end(),
                   [](const OverlayPixel& a, const OverlayPixel& b) { return a.y < b.y; });
  std::vector<std::int8_t> cells(static_cast<std::size_t>(map.width));
  std::size_t next = 0;
  int filled_row = -1;
  WritePngRows(path, w, h, [&](int y, std::uint8_t* rgb) {
    const int row = map.height - 1 - y / s;  // picture rows run top (largest y) down
    if (row != filled_row) map.fill(row, cells.data()), filled_row = row;
    for (int col = 0; col < map.width; ++col) {
      const Rgb c = CellColor(cells[col], options);
      for (int dx = 0; dx < s; ++dx) std::memcpy(rgb + 3 * (col * s + dx), c.data(), 3);
    }
    for (; next < overlay.size() && overlay[next].y == y; ++next) {
      std::memcpy(rgb + 3 * overlay[next].x, overlay[next].color.data(), 3);
    }
  });
}

void WriteMapPng(const std::string& path, const MapRows& map,
                 const std::vector<Eigen::Vector2d>& trajectory,
                 const std::vector<Segment2d>& loop_closures, const MapPngOptions& options) {
  const int s = options.scale;
  auto px = [&](const Eigen::Vector2d& p) { return MapPixel(map, s, p); };
  const int thickness = s >= 3 ? 2 : 1;
  std::vector<PixelLine> lines;
  for (const auto& [a, b] : loop_closures) {
    const Eigen::Vector2d pa = px(a), pb = px(b);
    lines.push_back({pa.x(), pa.y(), pb.x(), pb.y(), options.loop_closure_color, 1});
  }
  for (std::size_t i = 0; i + 1 < trajectory.size(); ++i) {
    const Eigen::Vector2d pa = px(trajectory[i]), pb = px(trajectory[i + 1]);
    lines.push_back({pa.x(), pa.y(), pb.x(), pb.y(), options.trajectory_color, thickness});
  }
  if (trajectory.size() == 1) {
    const Eigen::Vector2d p = px(trajectory[0]);
    lines.push_back({p.x(), p.y(), p.x(), p.y(), options.trajectory_color, thickness});
  }
  WriteMapPictureRows(path, map, lines, options);
}

void WriteMapPng(const std::string& path, const MapImage& map,
                 const std::vector<Eigen::Vector2d>& trajectory,
                 const std::vector<Segment2d>& loop_closures, const MapPngOptions& options) {
  MapRows rows;
  try {
    rows = RowsOf(map);
  } catch (const Error& e) {
    throw Error(std::string("WriteMapPng: ") + e.what());
  }
  WriteMapPng(path, rows, trajectory, loop_closures, options);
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
