// SPDX-License-Identifier: MIT
// Plots: where the frame and the data land in the image (worked out by hand from the
// documented layout), and what is rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"
#include "slam2d/eval/plot_png.h"

namespace slam2d {
namespace {

const Rgb kGrey{160, 160, 160};
const Rgb kRed{200, 0, 0};

TEST(PlotPng, FrameAndDataLandWhereTheLayoutPutsThem) {
  PlotSeries s;
  s.points = {{0, 0}, {10, 0}, {10, 5}};
  s.color = kRed;
  // 200 x 100 px, margin 10: the data area is 180 x 80 px; equal aspect gives 16 px per unit
  // (80 / 5), so 10 units take 160 px, centred: x = 0 at column 20 and x = 10 at column 180;
  // y = 0 at row 89 and y = 5 at row 9. The frame runs half a margin inside the border.
  const RgbImage image = DrawPlot({s}, {.width = 200, .height = 100, .margin = 10});
  ASSERT_EQ(image.width(), 200);
  ASSERT_EQ(image.height(), 100);
  for (int x = 20; x <= 180; ++x) EXPECT_EQ(image.at(x, 89), kRed) << x;
  for (int y = 9; y <= 89; ++y) EXPECT_EQ(image.at(180, y), kRed) << y;
  EXPECT_NE(image.at(19, 89), kRed);
  EXPECT_NE(image.at(181, 50), kRed);
  for (int x = 5; x <= 194; ++x) {
    EXPECT_EQ(image.at(x, 5), kGrey) << x;
    EXPECT_EQ(image.at(x, 94), kGrey) << x;
  }
  for (int y = 5; y <= 94; ++y) {
    EXPECT_EQ(image.at(5, y), kGrey) << y;
    EXPECT_EQ(image.at(194, y), kGrey) << y;
  }
  EXPECT_EQ(image.at(100, 50), (Rgb{255, 255, 255}));
}

TEST(PlotPng, MarkersAndTheZeroLineOfATimeSeries) {
  PlotSeries s;
  s.points = {{0, 1}, {4, 3}};
  s.color = kRed;
  s.markers = true;  // 3 x 3 dots, not joined
  // Free aspect, 100 x 60 px, margin 10: x 0..4 over columns 10..90 (20 px per unit), y 0..3
  // (the zero line widens the range down to 0) over rows 49..9 (40/3 px per unit).
  const RgbImage image = DrawPlot(
      {s}, {.width = 100, .height = 60, .margin = 10, .equal_aspect = false, .zero_line = true});
  for (int x = 10; x <= 90; ++x) EXPECT_EQ(image.at(x, 49), kGrey) << x;  // y = 0
  // (0, 1) is at column 10, row 49.5 - 13.33 = 36.17 -> pixel row 36; its dot covers 9..11,
  // 35..37.
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) EXPECT_EQ(image.at(10 + dx, 36 + dy), kRed) << dx << dy;
  }
  EXPECT_EQ(image.at(90, 9), kRed);   // (4, 3)
  EXPECT_NE(image.at(50, 22), kRed);  // not joined
  EXPECT_NE(image.at(50, 23), kRed);
}

TEST(PlotPng, WritesAPngAndRejectsEmptyInputOrBadSizes) {
  const auto path = std::filesystem::temp_directory_path() / "slam2d_test_metrics_plot.png";
  PlotSeries s;
  s.points = {{0, 0}, {10, 0}, {10, 5}};
  WritePlotPng(path.string(), {s}, {.width = 200, .height = 100, .margin = 10});
  const PngGray gray = ReadPngGray(path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(gray.width, 200);
  EXPECT_EQ(gray.height, 100);
  EXPECT_EQ(gray.pixels[89 * 200 + 100], 0);  // the black polyline
  try {
    WritePlotPng(path.string(), {});
    ADD_FAILURE() << "empty plot written";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": plot: nothing to draw"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  PlotSeries nan;
  nan.points = {{std::nan(""), 1.0}};
  EXPECT_THROW(DrawPlot({nan}), Error);
  EXPECT_THROW(DrawPlot({s}, {.width = 0}), Error);
  EXPECT_THROW(DrawPlot({s}, {.height = 20001}), Error);
}

}  // namespace
}  // namespace slam2d
