// SPDX-License-Identifier: MIT
// The rendered figures: the SVG parses as XML (tinyxml2) with its labels as text and one
// polyline per line series; the PNG has the figure's size and ink where the documented
// layout (margins and limits, worked out here) puts a pose, and none where nothing is drawn.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "slam2d/core/map_png.h"
#include "slam2d/eval/figure.h"

namespace slam2d {
namespace {

FigureSeries Series(std::vector<Eigen::Vector2d> points, std::string label = "",
                    Rgb color = {0, 0, 0}, double width = 1.5) {
  FigureSeries s;
  s.points = std::move(points);
  s.label = std::move(label);
  s.color = color;
  s.line_width_px = width;
  return s;
}

namespace fs = std::filesystem;

Figure TwoLines() {
  Figure f;
  f.title = "Two lines & a <title>";
  f.x_label = "x [m]";
  f.y_label = "y [m]";
  f.width = 400;
  f.height = 300;
  f.x_limits = Range{0, 10};
  f.y_limits = Range{0, 5};
  FigureSeries a = Series({}, "ground truth", {0, 0, 0}, 3);
  for (int i = 0; i <= 6; ++i) a.points.emplace_back(i, 1.0);
  FigureSeries b = Series({}, "estimate", {0, 0, 255}, 3);
  for (int i = 0; i <= 10; ++i) b.points.emplace_back(7.0, 0.4 * i);
  f.series = {a, b};
  return f;
}

void CollectText(const tinyxml2::XMLElement* e, std::set<std::string>& texts, int& polylines,
                 std::vector<std::size_t>& points) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string name = e->Name();
    if (name == "text" && e->GetText() != nullptr) texts.insert(e->GetText());
    if (name == "polyline") {
      ++polylines;
      std::istringstream is(e->Attribute("points"));
      std::string xy;
      std::size_t n = 0;
      while (is >> xy) n += xy.find(',') != std::string::npos;
      points.push_back(n);
    }
    CollectText(e->FirstChildElement(), texts, polylines, points);
  }
}

TEST(FigureRender, SvgIsXmlWithLabelsLegendAndOnePolylinePerSeries) {
  const std::string svg = FigureSvg(TwoLines());
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(svg.c_str()), tinyxml2::XML_SUCCESS) << doc.ErrorStr();
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_STREQ(root->Name(), "svg");
  EXPECT_EQ(root->IntAttribute("width"), 400);
  std::set<std::string> texts;
  int polylines = 0;
  std::vector<std::size_t> points;
  CollectText(root->FirstChildElement(), texts, polylines, points);
  for (const char* t :
       {"Two lines & a <title>", "x [m]", "y [m]", "ground truth", "estimate", "0", "5", "10"}) {
    EXPECT_TRUE(texts.count(t)) << t;
  }
  EXPECT_EQ(polylines, 2);
  EXPECT_EQ(points, (std::vector<std::size_t>{7, 11}));
}

TEST(FigureRender, PngHasTheSizeAndInkWhereTheLayoutPutsAPose) {
  const fs::path path = fs::temp_directory_path() / "slam2d_figure_render.png";
  WriteFigurePng(path.string(), TwoLines());
  const PngGray png = ReadPngGray(path.string());
  fs::remove(path);
  ASSERT_EQ(png.width, 400);
  ASSERT_EQ(png.height, 300);
  // Plot area [80, 376] x [48, 236] px (margins 80, 24, 48, 64) shows [0, 10] x [0, 5].
  auto pixel = [&](double x, double y) {
    const int col = static_cast<int>(80 + x / 10 * 296), row = static_cast<int>(236 - y / 5 * 188);
    return png.pixels[static_cast<std::size_t>(row) * png.width + col];
  };
  EXPECT_LT(pixel(3.0, 1.0), 60);   // on the black line
  EXPECT_LT(pixel(7.0, 2.6), 120);  // on the blue line (grey ~ 29)
  EXPECT_GT(pixel(3.0, 3.3), 240);  // nothing drawn there (between grid lines)
  EXPECT_GT(pixel(8.7, 0.5), 240);
  // Text was rendered: the title row has dark pixels.
  int dark = 0;
  for (int col = 0; col < png.width; ++col) dark += png.pixels[26 * png.width + col] < 128;
  EXPECT_GT(dark, 10);
}

TEST(FigureRender, RasterLiesBeneathItsDataExtent) {
  Figure f = TwoLines();
  f.series.clear();
  f.series.push_back(Series({{9, 4.5}}));
  f.series[0].kind = FigureSeries::Kind::kMarkers;
  RgbImage black(4, 2, {0, 0, 0});
  f.raster =
      FigureRaster{.image = black, .x0 = 2, .y0 = 1, .width = 4, .height = 2, .label = "map"};
  const fs::path path = fs::temp_directory_path() / "slam2d_figure_raster.png";
  WriteFigurePng(path.string(), f);
  const PngGray png = ReadPngGray(path.string());
  fs::remove(path);
  auto pixel = [&](double x, double y) {
    const int col = static_cast<int>(80 + x / 10 * 296), row = static_cast<int>(236 - y / 5 * 188);
    return png.pixels[static_cast<std::size_t>(row) * png.width + col];
  };
  EXPECT_LT(pixel(2.2, 1.2), 10);
  EXPECT_LT(pixel(5.8, 2.8), 10);
  EXPECT_GT(pixel(1.8, 2.0), 200);
  EXPECT_GT(pixel(6.2, 2.0), 200);
  EXPECT_GT(pixel(4.0, 3.2), 200);
  const std::string svg = FigureSvg(f);
  EXPECT_NE(svg.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);
}

}  // namespace
}  // namespace slam2d
