// SPDX-License-Identifier: MIT
// The plot rasteriser and PNG encoder, decoded back with libpng (ReadPngGray).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"
#include "slam2d/eval/plot_png.h"

namespace slam2d {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("slam2d_test_metrics_plot_" + name);
}

TEST(PlotPng, EncodedImageDecodesToTheSamePixels) {
  PlotImage image(40, 30);
  image.DrawLine(0, 10, 39, 10, {0, 0, 0});   // a horizontal black line on row 10
  image.DrawLine(5, 0, 5, 29, {0, 0, 0}, 3);  // a 3-px vertical line on columns 4..6
  const std::string png = EncodePlotPng(image);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto path = TempPath("lines.png");
  {
    std::ofstream out(path, std::ios::binary);
    out << png;
  }
  const PngGray gray = ReadPngGray(path.string());
  ASSERT_EQ(gray.width, 40);
  ASSERT_EQ(gray.height, 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      const bool on = y == 10 || (x >= 4 && x <= 6);
      EXPECT_EQ(gray.pixels[y * 40 + x], on ? 0 : 255) << x << "," << y;
    }
  }
  std::filesystem::remove(path);
}

TEST(PlotPng, WritesAFramedPlotAndRejectsEmptyInput) {
  const auto path = TempPath("plot.png");
  PlotSeries s;
  s.points = {{0, 0}, {10, 0}, {10, 5}};
  s.color = {200, 0, 0};
  WritePlotPng(path.string(), {s}, {.width = 200, .height = 100, .margin = 10});
  const PngGray gray = ReadPngGray(path.string());
  EXPECT_EQ(gray.width, 200);
  EXPECT_EQ(gray.height, 100);
  int dark = 0;
  for (unsigned char v : gray.pixels) dark += v < 128;
  EXPECT_GT(dark, 100);  // the polyline is there
  std::filesystem::remove(path);
  EXPECT_THROW(WritePlotPng(path.string(), {}), Error);
  EXPECT_THROW(PlotImage(0, 10), Error);
}

}  // namespace
}  // namespace slam2d
