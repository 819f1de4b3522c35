// SPDX-License-Identifier: MIT
#include "slam2d/eval/plot_png.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {

PlotImage::PlotImage(int width, int height, PlotColor background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 20000 || height > 20000) {
    throw Error("plot image size " + std::to_string(width) + "x" + std::to_string(height) +
                " is out of range (1..20000)");
  }
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

void PlotImage::Set(int x, int y, PlotColor c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  rgb_[i] = c.r;
  rgb_[i + 1] = c.g;
  rgb_[i + 2] = c.b;
}

PlotColor PlotImage::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void PlotImage::DrawLine(double x0, double y0, double x1, double y1, PlotColor c, int thickness) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  // Clamp far-away endpoints so a wild point cannot make the loop run forever.
  const double lim = 4.0 * std::max(width_, height_);
  auto clamp = [lim](double v) { return std::clamp(v, -lim, lim); };
  int ax = static_cast<int>(std::lround(clamp(x0))), ay = static_cast<int>(std::lround(clamp(y0)));
  const int bx = static_cast<int>(std::lround(clamp(x1))),
            by = static_cast<int>(std::lround(clamp(y1)));
  const int dx = std::abs(bx - ax), sx = ax < bx ? 1 : -1;
  const int dy = -std::abs(by - ay), sy = ay < by ? 1 : -1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  int err = dx + dy;
  while (true) {
    for (int oy = lo; oy <= hi; ++oy)
      for (int ox = lo; ox <= hi; ++ox) Set(ax + ox, ay + oy, c);
    if (ax == bx && ay == by) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      ax += sx;
    }
    if (e2 <= dx) {
      err += dx;
      ay += sy;
    }
  }
}

namespace {

void AppendU32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s.push_back(static_cast<char>((v >> shift) & 0xff));
}

void AppendChunk(std::string& png, const char* type, const std::string& data) {
  AppendU32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()));
  AppendU32(png, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::string EncodePlotPng(const PlotImage& image) {
  const std::size_t row = static_cast<std::size_t>(image.width()) * 3;
  std::string raw;
  raw.reserve((row + 1) * image.height());
  const auto& px = image.pixels();
  for (int y = 0; y < image.height(); ++y) {
    raw.push_back('\0');  // filter type 0 (none)
    raw.append(reinterpret_cast<const char*>(px.data()) + y * row, row);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                6) != Z_OK) {
    throw Error("PNG encoding: zlib compression failed");
  }
  packed.resize(packed_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  AppendU32(ihdr, static_cast<std::uint32_t>(image.width()));
  AppendU32(ihdr, static_cast<std::uint32_t>(image.height()));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bit, RGB, deflate, filter 0, no interlace
  AppendChunk(png, "IHDR", ihdr);
  AppendChunk(png, "IDAT", packed);
  AppendChunk(png, "IEND", "");
  return png;
}

void WritePlotPng(const std::string& path, const std::vector<PlotSeries>& series,
                  const PlotOptions& o) {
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
  if (!(x_lo <= x_hi)) throw Error("plot " + path + ": nothing to draw (no finite points)");
  if (o.zero_line) {
    y_lo = std::min(y_lo, 0.0);
    y_hi = std::max(y_hi, 0.0);
  }
  PlotImage image(o.width, o.height);
  const double inner_w = std::max(1, o.width - 2 * o.margin),
               inner_h = std::max(1, o.height - 2 * o.margin);
  const double span_x = std::max(x_hi - x_lo, 1e-9), span_y = std::max(y_hi - y_lo, 1e-9);
  double sx = inner_w / span_x, sy = inner_h / span_y;
  if (o.equal_aspect) sx = sy = std::min(sx, sy);
  // Centre the data in the frame.
  const double off_x = o.margin + 0.5 * (inner_w - sx * span_x);
  const double off_y = o.margin + 0.5 * (inner_h - sy * span_y);
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(off_x + (p.x() - x_lo) * sx,
                           o.height - 1 - (off_y + (p.y() - y_lo) * sy));
  };
  const PlotColor grey{160, 160, 160};
  const double l = o.margin / 2.0, r = o.width - 1 - o.margin / 2.0, t = o.margin / 2.0,
               b = o.height - 1 - o.margin / 2.0;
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
  WriteBytesAtomically(path, EncodePlotPng(image));
}

}  // namespace slam2d
