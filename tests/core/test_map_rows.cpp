// SPDX-License-Identifier: MIT
// Maps written a row at a time: the PGM streamed from the tiled grid is the dense map's file
// byte for byte and reads back (map_yaml_reader) as its trinary cells; the PNG written by
// libpng's row API decodes to the picture drawn whole on an RgbImage.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include "file_bytes.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/tiled_occupancy_grid.h"

namespace slam2d {
namespace {

using slam2d::testing::ReadBytes;

std::vector<PosedScan> Scans() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<PosedScan> scans;
  for (int i = 0; i < 30; ++i) {
    LaserScan s;
    s.angle_min = -std::numbers::pi / 2;
    s.angle_increment = std::numbers::pi / 120;
    s.max_range = 8.0;
    for (int b = 0; b < 121; ++b) s.ranges.push_back(static_cast<float>(1.0 + 7.5 * u(rng)));
    scans.push_back({Pose2(0.2 * i, 0.1 * std::sin(0.5 * i), 0.1 * i), s});
  }
  return scans;
}

std::vector<std::uint8_t> DecodeRgb(const std::string& path, int* w, int* h) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_file(&image, path.c_str())) << path;
  image.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> px(PNG_IMAGE_SIZE(image));
  EXPECT_TRUE(png_image_finish_read(&image, nullptr, px.data(), 0, nullptr)) << path;
  *w = static_cast<int>(image.width);
  *h = static_cast<int>(image.height);
  return px;
}

class MapRowsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("slam2d_map_rows_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(MapRowsTest, StreamedPgmIsTheDenseMapsFileAndReadsBackAsItsCells) {
  const std::vector<PosedScan> scans = Scans();
  const MapImage dense = BuildOccupancyGrid(scans).ToMapImage();
  const TiledOccupancyGrid tiled = BuildTiledOccupancyGrid(scans);
  WriteMapPgmYaml((dir_ / "dense").string(), dense);
  WriteMapPgmYaml((dir_ / "tiled").string(), tiled.Rows());
  EXPECT_EQ(ReadBytes(dir_ / "dense.pgm"), ReadBytes(dir_ / "tiled.pgm"));
  const MapImage back = ReadMapYaml((dir_ / "tiled.yaml").string());
  ASSERT_EQ(back.width, dense.width);
  ASSERT_EQ(back.height, dense.height);
  EXPECT_NEAR((back.origin - dense.origin).norm(), 0.0, 1e-9);
  int free = 0, occupied = 0;
  for (std::size_t k = 0; k < dense.cells.size(); ++k) {
    // Trinary with the written thresholds (0.196 -> 20, 0.65 -> 65).
    const int v = dense.cells[k];
    const int want = v < 0 ? -1 : v <= 20 ? 0 : v >= 65 ? 100 : -1;
    ASSERT_EQ(back.cells[k], want) << "cell " << k;
    free += want == 0, occupied += want == 100;
  }
  EXPECT_GT(free, 1000);
  EXPECT_GT(occupied, 100);
}

TEST_F(MapRowsTest, RowByRowPngDecodesToThePictureDrawnWhole) {
  const std::vector<PosedScan> scans = Scans();
  const MapImage dense = BuildOccupancyGrid(scans).ToMapImage();
  const TiledOccupancyGrid tiled = BuildTiledOccupancyGrid(scans);
  std::vector<Eigen::Vector2d> path;
  for (const PosedScan& ps : scans) path.push_back(ps.T_world_robot.translation());
  path.push_back({-50.0, 3.0});  // a segment leaving the map: clipped the same way
  const std::vector<Segment2d> loops = {{path[2], path[25]}, {path[0], {40.0, -40.0}}};
  for (const int scale : {1, 2, 3}) {
    MapPngOptions o;
    o.scale = scale;
    // The reference: the whole picture on one canvas, lines drawn in the writer's order.
    RgbImage canvas = DrawMap(dense, o);
    auto px = [&](const Eigen::Vector2d& p) { return MapPixel(dense, scale, p); };
    for (const auto& [a, b] : loops) {
      canvas.DrawLine(px(a).x(), px(a).y(), px(b).x(), px(b).y(), o.loop_closure_color, 1);
    }
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      canvas.DrawLine(px(path[i]).x(), px(path[i]).y(), px(path[i + 1]).x(),
                      px(path[i + 1]).y(), o.trajectory_color, scale >= 3 ? 2 : 1);
    }
    const std::string file = (dir_ / ("map" + std::to_string(scale) + ".png")).string();
    WriteMapPng(file, tiled.Rows(), path, loops, o);
    int w = 0, h = 0;
    const std::vector<std::uint8_t> decoded = DecodeRgb(file, &w, &h);
    EXPECT_EQ(w, canvas.width());
    EXPECT_EQ(h, canvas.height());
    EXPECT_TRUE(decoded == canvas.pixels()) << "scale " << scale;
  }
}

TEST_F(MapRowsTest, RowWriterReportsAnUnwritableFile) {
  const TiledOccupancyGrid tiled = BuildTiledOccupancyGrid(Scans());
  EXPECT_THROW(WriteMapPng((dir_ / "no" / "such" / "dir.png").string(), tiled.Rows(), {}),
               Error);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "no"));
}

}  // namespace
}  // namespace slam2d
