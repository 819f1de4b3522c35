// SPDX-License-Identifier: MIT
// The RGB raster shared by map pictures and plots: its line rasteriser against the
// nearest-pixel rule, its pen, clipping, and its PNG encoding decoded back with libpng.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "slam2d/core/error.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/rgb_image.h"

namespace slam2d {
namespace {

const Rgb kBlack{0, 0, 0};
const Rgb kWhite{255, 255, 255};

int CountColor(const RgbImage& image, const Rgb& c) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) n += image.at(x, y) == c;
  }
  return n;
}

TEST(RgbImage, EncodedImageDecodesToTheSamePixels) {
  RgbImage image(40, 30);
  image.DrawLine(0.5, 10.5, 39.5, 10.5, kBlack);   // row 10
  image.DrawLine(5.5, 0.5, 5.5, 29.5, kBlack, 3);  // a 3-px pen: columns 4..6
  image.Set(20, 20, {200, 10, 10});
  const std::string png = EncodePng(image);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto path = std::filesystem::temp_directory_path() / "slam2d_test_rgb_image.png";
  WritePng(path.string(), image);
  const PngGray gray = ReadPngGray(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(gray.width, 40);
  ASSERT_EQ(gray.height, 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      if (x == 20 && y == 20) continue;
      const bool on = y == 10 || (x >= 4 && x <= 6);
      EXPECT_EQ(gray.pixels[y * 40 + x], on ? 0 : 255) << x << "," << y;
    }
  }
  // libpng's grey of (200, 10, 10) is its luminance, well below white and above black.
  EXPECT_GT(gray.pixels[20 * 40 + 20], 20);
  EXPECT_LT(gray.pixels[20 * 40 + 20], 120);
}

TEST(RgbImage, ThinLineTakesTheNearestPixelInEveryColumn) {
  // From pixel (0, 0) to pixel (9, 4): in column x the ideal line is at y = 4x/9, and
  // Bresenham sets exactly the nearest pixel (no ties on this slope).
  RgbImage image(12, 8);
  image.DrawLine(0.2, 0.7, 9.9, 4.1, kBlack);
  for (int x = 0; x < 12; ++x) {
    for (int y = 0; y < 8; ++y) {
      const bool on = x <= 9 && y == static_cast<int>(std::lround(4.0 * x / 9.0));
      EXPECT_EQ(image.at(x, y) == kBlack, on) << x << "," << y;
    }
  }
  EXPECT_EQ(CountColor(image, kBlack), 10);
}

TEST(RgbImage, PenOfTwoExtendsRightAndDownAndADotIsASquare) {
  RgbImage image(10, 10);
  image.DrawLine(3.5, 4.5, 3.5, 4.5, kBlack, 2);
  EXPECT_EQ(CountColor(image, kBlack), 4);
  for (const auto& [x, y] : {std::pair{3, 4}, {4, 4}, {3, 5}, {4, 5}}) {
    EXPECT_EQ(image.at(x, y), kBlack) << x << "," << y;
  }
  RgbImage five(10, 10);
  five.DrawLine(4.5, 4.5, 4.5, 4.5, kBlack, 5);  // columns and rows 2..6
  EXPECT_EQ(CountColor(five, kBlack), 25);
  EXPECT_EQ(five.at(2, 2), kBlack);
  EXPECT_EQ(five.at(6, 6), kBlack);
}

TEST(RgbImage, ClipsFarSegmentsAndSkipsNonFiniteOnes) {
  RgbImage image(20, 20);
  // From far left of the image to its pixel (10, 10): the visible part is row 10, 0..10.
  image.DrawLine(-1e12, 10.5, 10.5, 10.5, kBlack);
  for (int x = 0; x < 20; ++x) EXPECT_EQ(image.at(x, 10) == kBlack, x <= 10) << x;
  EXPECT_EQ(CountColor(image, kBlack), 11);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  image.DrawLine(nan, 1.0, 5.0, 5.0, {1, 2, 3});
  image.DrawLine(1.0, 1.0, inf, 5.0, {1, 2, 3});
  EXPECT_EQ(CountColor(image, {1, 2, 3}), 0);
  EXPECT_EQ(CountColor(image, kWhite), 400 - 11);
}

TEST(RgbImage, RejectsEmptyAndHugeSizes) {
  EXPECT_THROW(RgbImage(0, 10), Error);
  EXPECT_THROW(RgbImage(10, -1), Error);
  EXPECT_THROW(RgbImage(100000, 100000), Error);
  RgbImage image(2, 1, {7, 8, 9});
  EXPECT_EQ(image.at(1, 0), (Rgb{7, 8, 9}));
  EXPECT_EQ(image.pixels().size(), 6u);
}

}  // namespace
}  // namespace slam2d
