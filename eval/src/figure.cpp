// SPDX-License-Identifier: MIT
// The figure's layout (data range, ticks, pixel mapping) and histograms; no rendering here.
#include "slam2d/eval/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {
namespace {

/// The series' and raster's finite extent; lo > hi when there is nothing.
void DataExtent(const Figure& f, Range& x, Range& y) {
  const double inf = std::numeric_limits<double>::infinity();
  x = {inf, -inf};
  y = {inf, -inf};
  auto add = [&](double px, double py) {
    if (!std::isfinite(px) || !std::isfinite(py)) return;
    x = {std::min(x.lo, px), std::max(x.hi, px)};
    y = {std::min(y.lo, py), std::max(y.hi, py)};
  };
  for (const FigureSeries& s : f.series) {
    const double half = s.kind == FigureSeries::Kind::kBars ? 0.5 * s.bar_width : 0.0;
    for (const Eigen::Vector2d& p : s.points) {
      add(p.x() - half, p.y());
      add(p.x() + half, p.y());
      if (s.kind == FigureSeries::Kind::kBars) add(p.x(), 0.0);
    }
  }
  if (f.raster) {
    add(f.raster->x0, f.raster->y0);
    add(f.raster->x0 + f.raster->width, f.raster->y0 + f.raster->height);
  }
}

Range Padded(Range r) {
  const double span = r.hi - r.lo;
  const double pad = span > 0 ? 0.04 * span : std::max(0.5, 0.1 * std::abs(r.lo));
  return {r.lo - pad, r.hi + pad};
}

/// Widens the range with the smaller scale so one unit takes as many px on both axes.
void EqualAspect(FigureLayout& l) {
  const double w = l.right - l.left, h = l.bottom - l.top;
  const double sx = w / (l.x.hi - l.x.lo), sy = h / (l.y.hi - l.y.lo);
  const double s = std::min(sx, sy);
  const double cx = 0.5 * (l.x.lo + l.x.hi), cy = 0.5 * (l.y.lo + l.y.hi);
  l.x = {cx - 0.5 * w / s, cx + 0.5 * w / s};
  l.y = {cy - 0.5 * h / s, cy + 0.5 * h / s};
}

}  // namespace

Eigen::Vector2d FigureLayout::ToPixel(const Eigen::Vector2d& p) const {
  return {left + (p.x() - x.lo) / (x.hi - x.lo) * (right - left),
          bottom - (p.y() - y.lo) / (y.hi - y.lo) * (bottom - top)};
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return {};
  // The smallest 1-2-5 step at least (hi - lo) / target, one notch finer while it leaves
  // fewer than two ticks in the range.
  const double raw = (hi - lo) / target;
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  int m = 0;  // index into {1, 2, 5}
  static constexpr double kMantissa[] = {1.0, 2.0, 5.0};
  while (kMantissa[m] * mag < raw * (1 - 1e-12)) {
    if (++m == 3) {
      m = 0;
      mag *= 10.0;
    }
  }
  for (;;) {
    const double step = kMantissa[m] * mag;
    std::vector<double> ticks;
    for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
      const double v = k * step;
      ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
    }
    if (ticks.size() >= 2) return ticks;
    if (--m < 0) {
      m = 2;
      mag /= 10.0;
    }
  }
}

std::string TickLabel(double value, double step) {
  const int decimals =
      step > 0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9) : 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  if (s.starts_with('-') && s.find_first_not_of("0.", 1) == std::string::npos) s.erase(0, 1);
  return s;
}

FigureLayout LayoutFigure(const Figure& f) {
  if (f.width < 200 || f.height < 200 || f.width > 10000 || f.height > 10000) {
    throw Error("figure size " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                " is out of range (200..10000 px)");
  }
  FigureLayout l;
  l.left = FigureLayout::kLeft;
  l.top = FigureLayout::kTop;
  l.right = f.width - FigureLayout::kRight;
  l.bottom = f.height - FigureLayout::kBottom;
  Range x, y;
  DataExtent(f, x, y);
  if (!(x.lo <= x.hi) && !(f.x_limits && f.y_limits)) {
    throw Error("figure \"" + f.title + "\": nothing to draw (no finite points)");
  }
  if (f.y_from_zero) y = {std::min(y.lo, 0.0), std::max(y.hi, 0.0)};
  l.x = f.x_limits ? *f.x_limits : Padded(x);
  l.y = f.y_limits ? *f.y_limits : Padded(y);
  if (f.y_from_zero && !f.y_limits && y.lo >= 0.0) l.y.lo = 0.0;
  if (!(l.x.hi > l.x.lo) || !(l.y.hi > l.y.lo)) {
    throw Error("figure \"" + f.title + "\": empty axis limits");
  }
  if (f.equal_aspect) EqualAspect(l);
  const double w = l.right - l.left, h = l.bottom - l.top;
  l.x_ticks = NiceTicks(l.x.lo, l.x.hi, std::max(2, static_cast<int>(w / 90)));
  l.y_ticks = NiceTicks(l.y.lo, l.y.hi, std::max(2, static_cast<int>(h / 70)));
  return l;
}

Histogram ComputeHistogram(const std::vector<double>& values, int bins) {
  if (bins < 1) throw Error("histogram: bins must be >= 1");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  Histogram h;
  if (!(lo <= hi)) return h;
  if (hi == lo) {
    h.lo = lo - 0.5;
    h.bin_width = 1.0;
    h.counts.assign(1, 0);
  } else {
    h.lo = lo;
    h.bin_width = (hi - lo) / bins;
    h.counts.assign(static_cast<std::size_t>(bins), 0);
  }
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const auto i = static_cast<std::size_t>(std::floor((v - h.lo) / h.bin_width));
    ++h.counts[std::min(i, h.counts.size() - 1)];
  }
  return h;
}

}  // namespace slam2d
