// SPDX-License-Identifier: MIT
// DrawFigure: the one drawing of a figure, on whichever canvas renders it.
#include <algorithm>
#include <cmath>

#include "figure_canvas.h"

namespace slam2d::figure_detail {
namespace {

const Rgb kBlack{0, 0, 0};
const Rgb kWhite{255, 255, 255};
const Rgb kGrid{225, 225, 225};
const Rgb kFrameGrey{120, 120, 120};
constexpr double kTickFont = 12, kLabelFont = 14, kTitleFont = 16, kLegendFont = 12;
constexpr double kTickLength = 5;

double Step(const std::vector<double>& ticks) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
}

void DrawSeries(const FigureSeries& s, const FigureLayout& l, Canvas& c) {
  using Kind = FigureSeries::Kind;
  if (s.kind == Kind::kLine) {
    std::vector<Eigen::Vector2d> px;
    px.reserve(s.points.size());
    for (const Eigen::Vector2d& p : s.points) px.push_back(l.ToPixel(p));
    c.Polyline(px, s.color, s.line_width_px);
  } else if (s.kind == Kind::kMarkers) {
    for (const Eigen::Vector2d& p : s.points) c.Circle(l.ToPixel(p), s.line_width_px, s.color);
  } else {
    for (const Eigen::Vector2d& p : s.points) {
      const Eigen::Vector2d a = l.ToPixel({p.x() - 0.5 * s.bar_width, std::max(p.y(), 0.0)});
      const Eigen::Vector2d b = l.ToPixel({p.x() + 0.5 * s.bar_width, std::min(p.y(), 0.0)});
      c.Rect({a.x(), a.y(), b.x() - a.x(), b.y() - a.y()}, &s.color, &kWhite, 0.5);
    }
  }
}

void DrawAxes(const Figure& f, const FigureLayout& l, Canvas& c) {
  const Box plot{l.left, l.top, l.right - l.left, l.bottom - l.top};
  c.Rect(plot, nullptr, &kBlack, 1.0);
  const double xs = Step(l.x_ticks), ys = Step(l.y_ticks);
  for (double t : l.x_ticks) {
    const double x = l.ToPixel({t, l.y.lo}).x();
    c.Line({x, l.bottom}, {x, l.bottom + kTickLength}, kBlack, 1.0);
    c.Text(TickLabel(t, xs), x, l.bottom + kTickLength + kTickFont + 2, kTickFont, Anchor::kMiddle,
           false, false, kBlack);
  }
  for (double t : l.y_ticks) {
    const double y = l.ToPixel({l.x.lo, t}).y();
    c.Line({l.left - kTickLength, y}, {l.left, y}, kBlack, 1.0);
    c.Text(TickLabel(t, ys), l.left - kTickLength - 3, y + 0.35 * kTickFont, kTickFont,
           Anchor::kEnd, false, false, kBlack);
  }
  c.Text(f.x_label, 0.5 * (l.left + l.right), f.height - 16, kLabelFont, Anchor::kMiddle, false,
         false, kBlack);
  c.Text(f.y_label, 20, 0.5 * (l.top + l.bottom), kLabelFont, Anchor::kMiddle, false, true, kBlack);
  c.Text(f.title, 0.5 * f.width, 30, kTitleFont, Anchor::kMiddle, true, false, kBlack);
}

void DrawLegend(const Figure& f, const FigureLayout& l, Canvas& c) {
  struct Entry {
    const std::string* label;
    const FigureSeries* series;  ///< null: the raster
  };
  std::vector<Entry> entries;
  if (f.raster && !f.raster->label.empty()) entries.push_back({&f.raster->label, nullptr});
  for (const FigureSeries& s : f.series) {
    if (!s.label.empty()) entries.push_back({&s.label, &s});
  }
  if (entries.empty()) return;
  double text_w = 0;
  for (const Entry& e : entries) text_w = std::max(text_w, TextWidth(*e.label, kLegendFont));
  constexpr double kRow = 18, kSwatch = 24, kPad = 8;
  const Box box{l.right - kPad - (kPad + kSwatch + 6 + text_w + kPad), l.top + kPad,
                kPad + kSwatch + 6 + text_w + kPad, kPad + kRow * entries.size() + kPad - 4};
  c.Rect(box, &kWhite, &kFrameGrey, 1.0);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double mid = box.y + kPad + kRow * i + 0.5 * (kRow - 4);
    const double x0 = box.x + kPad;
    const FigureSeries* s = entries[i].series;
    const Rgb raster_grey{150, 150, 150};
    if (s == nullptr || s->kind == FigureSeries::Kind::kBars) {
      c.Rect({x0, mid - 5, kSwatch, 10}, s ? &s->color : &raster_grey, &kFrameGrey, 0.5);
    } else if (s->kind == FigureSeries::Kind::kMarkers) {
      c.Circle({x0 + 0.5 * kSwatch, mid}, std::max(2.5, s->line_width_px), s->color);
    } else {
      c.Line({x0, mid}, {x0 + kSwatch, mid}, s->color, std::max(2.0, s->line_width_px));
    }
    c.Text(*entries[i].label, x0 + kSwatch + 6, mid + 0.35 * kLegendFont, kLegendFont,
           Anchor::kStart, false, false, kBlack);
  }
}

}  // namespace

double TextWidth(const std::string& text, double size) {
  std::size_t glyphs = 0;  // UTF-8 code points
  for (unsigned char ch : text) glyphs += (ch & 0xC0) != 0x80;
  return 0.6 * size * static_cast<double>(glyphs);
}

void DrawFigure(const Figure& f, const FigureLayout& l, Canvas& c) {
  c.Rect({0, 0, static_cast<double>(f.width), static_cast<double>(f.height)}, &kWhite, nullptr, 0);
  const Box plot{l.left, l.top, l.right - l.left, l.bottom - l.top};
  c.BeginClip(plot);
  if (f.raster) {
    const FigureRaster& r = *f.raster;
    const Eigen::Vector2d a = l.ToPixel({r.x0, r.y0 + r.height});
    const Eigen::Vector2d b = l.ToPixel({r.x0 + r.width, r.y0});
    c.Image(r.image, {a.x(), a.y(), b.x() - a.x(), b.y() - a.y()});
  } else {
    for (double t : l.x_ticks) {
      const double x = l.ToPixel({t, 0}).x();
      c.Line({x, l.top}, {x, l.bottom}, kGrid, 1.0);
    }
    for (double t : l.y_ticks) {
      const double y = l.ToPixel({0, t}).y();
      c.Line({l.left, y}, {l.right, y}, kGrid, 1.0);
    }
  }
  for (const FigureSeries& s : f.series) DrawSeries(s, l, c);
  c.EndClip();
  DrawAxes(f, l, c);
  DrawLegend(f, l, c);
}

}  // namespace slam2d::figure_detail
