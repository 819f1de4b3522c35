// SPDX-License-Identifier: MIT
// The figure rendered by cairo (anti-aliased lines and real text through fontconfig) and encoded
// as PNG by cairo. The only file that sees cairo's (and fontconfig's) headers.
#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "figure_canvas.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace figure_detail {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

void Check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error(std::string("cairo: ") + what + ": " + cairo_status_to_string(status));
  }
}

class CairoCanvas : public Canvas {
 public:
  explicit CairoCanvas(cairo_t* cr) : cr_(cr) {}

  void BeginClip(const Box& b) override {
    cairo_save(cr_);
    cairo_rectangle(cr_, b.x, b.y, b.w, b.h);
    cairo_clip(cr_);
  }
  void EndClip() override { cairo_restore(cr_); }
  void Rect(const Box& b, const Rgb* fill, const Rgb* stroke, double width) override {
    cairo_rectangle(cr_, b.x, b.y, b.w, b.h);
    if (fill) {
      SetColour(*fill);
      if (stroke) {
        cairo_fill_preserve(cr_);
      } else {
        cairo_fill(cr_);
      }
    }
    if (stroke) Stroke(*stroke, width);
    cairo_new_path(cr_);
  }
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& color,
            double width) override {
    cairo_move_to(cr_, a.x(), a.y());
    cairo_line_to(cr_, b.x(), b.y());
    Stroke(color, width);
  }
  void Polyline(const std::vector<Eigen::Vector2d>& points, const Rgb& color,
                double width) override {
    if (points.empty()) return;
    cairo_move_to(cr_, points[0].x(), points[0].y());
    for (std::size_t i = 1; i < points.size(); ++i)
      cairo_line_to(cr_, points[i].x(), points[i].y());
    if (points.size() == 1) cairo_line_to(cr_, points[0].x(), points[0].y());
    cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
    Stroke(color, width);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
  }
  void Circle(const Eigen::Vector2d& c, double r, const Rgb& fill) override {
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, c.x(), c.y(), r, 0.0, 6.283185307179586);
    SetColour(fill);
    cairo_fill(cr_);
  }
  void Text(const std::string& text, double x, double y, double size, Anchor anchor, bool bold,
            bool vertical, const Rgb& color) override {
    if (text.empty()) return;
    cairo_save(cr_);
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, text.c_str(), &ext);
    cairo_translate(cr_, x, y);
    if (vertical) cairo_rotate(cr_, -1.5707963267948966);
    const double shift = anchor == Anchor::kStart    ? 0.0
                         : anchor == Anchor::kMiddle ? 0.5 * ext.x_advance
                                                     : ext.x_advance;
    cairo_move_to(cr_, -shift, 0.0);
    SetColour(color);
    cairo_show_text(cr_, text.c_str());
    cairo_restore(cr_);
  }
  void Image(const RgbImage& image, const Box& b) override {
    const int w = image.width(), h = image.height();
    Surface s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
    Check(cairo_surface_status(s.get()), "raster surface");
    cairo_surface_flush(s.get());
    unsigned char* data = cairo_image_surface_get_data(s.get());
    const int stride = cairo_image_surface_get_stride(s.get());
    const std::vector<std::uint8_t>& rgb = image.pixels();
    for (int y = 0; y < h; ++y) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = 0; x < w; ++x) {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 3;
        row[x] = (std::uint32_t{rgb[i]} << 16) | (std::uint32_t{rgb[i + 1]} << 8) | rgb[i + 2];
      }
    }
    cairo_surface_mark_dirty(s.get());
    cairo_save(cr_);
    cairo_translate(cr_, b.x, b.y);
    cairo_scale(cr_, b.w / w, b.h / h);
    cairo_set_source_surface(cr_, s.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr_), CAIRO_FILTER_NEAREST);
    cairo_paint(cr_);
    cairo_restore(cr_);
  }

 private:
  void SetColour(const Rgb& c) {
    cairo_set_source_rgb(cr_, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0);
  }
  void Stroke(const Rgb& c, double width) {
    SetColour(c);
    cairo_set_line_width(cr_, width);
    cairo_stroke(cr_);
  }
  cairo_t* cr_;
};

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// cairo's and fontconfig's caches live until exit; released then so that a leak checker
/// (the sanitizer builds) sees only what slam2d itself leaves.
void ReleaseFontCachesAtExit() {
  static const bool registered = [] {
    return std::atexit([] {
      cairo_debug_reset_static_data();
      FcFini();
    }) == 0;
  }();
  (void)registered;
}

std::string RenderPng(const Figure& figure) {
  const FigureLayout layout = LayoutFigure(figure);
  ReleaseFontCachesAtExit();
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, figure.width, figure.height));
  Check(cairo_surface_status(surface.get()), "image surface");
  {
    Context cr(cairo_create(surface.get()));
    CairoCanvas canvas(cr.get());
    DrawFigure(figure, layout, canvas);
    Check(cairo_status(cr.get()), "drawing");
  }
  std::string png;
  Check(cairo_surface_write_to_png_stream(surface.get(), AppendToString, &png), "PNG encoding");
  return png;
}

}  // namespace
}  // namespace figure_detail

void WriteFigurePng(const std::string& path, const Figure& figure) {
  std::string png;
  try {
    png = figure_detail::RenderPng(figure);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  WriteFileAtomically(path, [&](std::ostream& os) {
    os.write(png.data(), static_cast<std::streamsize>(png.size()));
  });
}

}  // namespace slam2d
