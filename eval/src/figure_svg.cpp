// SPDX-License-Identifier: MIT
// The figure as SVG text: written directly (no library), so labels stay <text> a reader can
// search and each line series stays one <polyline>.
#include <cstdio>
#include <sstream>
#include <string>

#include "figure_canvas.h"
#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace figure_detail {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string Colour(const Rgb& c) {
  return "rgb(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) +
         ")";
}

std::string Escaped(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (std::size_t k = 0; k < 4; ++k) {
      out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
    }
  }
  return out;
}

class SvgCanvas : public Canvas {
 public:
  explicit SvgCanvas(std::ostream& os) : os_(os) {}

  void BeginClip(const Box& b) override {
    const std::string id = "clip" + std::to_string(++clips_);
    os_ << "<clipPath id=\"" << id << "\"><rect x=\"" << Num(b.x) << "\" y=\"" << Num(b.y)
        << "\" width=\"" << Num(b.w) << "\" height=\"" << Num(b.h) << "\"/></clipPath>\n"
        << "<g clip-path=\"url(#" << id << ")\">\n";
  }
  void EndClip() override { os_ << "</g>\n"; }
  void Rect(const Box& b, const Rgb* fill, const Rgb* stroke, double width) override {
    os_ << "<rect x=\"" << Num(b.x) << "\" y=\"" << Num(b.y) << "\" width=\"" << Num(b.w)
        << "\" height=\"" << Num(b.h) << "\" fill=\"" << (fill ? Colour(*fill) : "none") << "\"";
    if (stroke)
      os_ << " stroke=\"" << Colour(*stroke) << "\" stroke-width=\"" << Num(width) << "\"";
    os_ << "/>\n";
  }
  void Line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Rgb& color,
            double width) override {
    os_ << "<line x1=\"" << Num(a.x()) << "\" y1=\"" << Num(a.y()) << "\" x2=\"" << Num(b.x())
        << "\" y2=\"" << Num(b.y()) << "\" stroke=\"" << Colour(color) << "\" stroke-width=\""
        << Num(width) << "\"/>\n";
  }
  void Polyline(const std::vector<Eigen::Vector2d>& points, const Rgb& color,
                double width) override {
    os_ << "<polyline fill=\"none\" stroke=\"" << Colour(color) << "\" stroke-width=\""
        << Num(width) << "\" stroke-linejoin=\"round\" points=\"";
    for (std::size_t i = 0; i < points.size(); ++i) {
      os_ << (i ? " " : "") << Num(points[i].x()) << "," << Num(points[i].y());
    }
    os_ << "\"/>\n";
  }
  void Circle(const Eigen::Vector2d& c, double r, const Rgb& fill) override {
    os_ << "<circle cx=\"" << Num(c.x()) << "\" cy=\"" << Num(c.y()) << "\" r=\"" << Num(r)
        << "\" fill=\"" << Colour(fill) << "\"/>\n";
  }
  void Text(const std::string& text, double x, double y, double size, Anchor anchor, bool bold,
            bool vertical, const Rgb& color) override {
    if (text.empty()) return;
    static constexpr const char* kAnchors[] = {"start", "middle", "end"};
    os_ << "<text x=\"" << Num(x) << "\" y=\"" << Num(y) << "\" font-size=\"" << Num(size)
        << "\" text-anchor=\"" << kAnchors[static_cast<int>(anchor)] << "\" fill=\""
        << Colour(color) << "\"" << (bold ? " font-weight=\"bold\"" : "");
    if (vertical) os_ << " transform=\"rotate(-90 " << Num(x) << " " << Num(y) << ")\"";
    os_ << ">" << Escaped(text) << "</text>\n";
  }
  void Image(const RgbImage& image, const Box& b) override {
    os_ << "<image x=\"" << Num(b.x) << "\" y=\"" << Num(b.y) << "\" width=\"" << Num(b.w)
        << "\" height=\"" << Num(b.h)
        << "\" preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" "
           "href=\"data:image/png;base64,"
        << Base64(EncodePng(image)) << "\"/>\n";
  }

 private:
  std::ostream& os_;
  int clips_ = 0;
};

}  // namespace
}  // namespace figure_detail

std::string FigureSvg(const Figure& figure) {
  const FigureLayout layout = LayoutFigure(figure);
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << figure.width << "\" height=\""
     << figure.height << "\" viewBox=\"0 0 " << figure.width << " " << figure.height
     << "\" font-family=\"DejaVu Sans, Arial, sans-serif\">\n"
     << "<title>" << figure_detail::Escaped(figure.title) << "</title>\n";
  figure_detail::SvgCanvas canvas(os);
  figure_detail::DrawFigure(figure, layout, canvas);
  os << "</svg>\n";
  return os.str();
}

void WriteFigureSvg(const std::string& path, const Figure& figure) {
  std::string svg;
  try {
    svg = FigureSvg(figure);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  WriteFileAtomically(path, [&](std::ostream& os) { os << svg; });
}

}  // namespace slam2d
