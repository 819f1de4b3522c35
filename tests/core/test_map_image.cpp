// SPDX-License-Identifier: MIT
// PGM/YAML (ROS map_server) and PNG map files: round trips, orientation, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "file_bytes.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/map_png.h"

namespace slam2d {
namespace {

using slam2d::testing::ReadBytes;

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("slam2d_test_map_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void Spit(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

/// 4 x 3 map, asymmetric so a flipped or transposed image is caught.
MapImage SmallMap() {
  MapImage m;
  m.resolution = 0.1;
  m.origin = {-1.25, 2.5};
  m.width = 4;
  m.height = 3;
  // row 0 (bottom): -1 0 10 50 ; row 1: 70 100 0 0 ; row 2 (top): 100 -1 -1 0
  m.cells = {-1, 0, 10, 50, 70, 100, 0, 0, 100, -1, -1, 0};
  return m;
}

TEST(MapImage, PgmYamlRoundTripKeepsClassesOrientationAndGeometry) {
  const fs::path dir = TempDir("roundtrip");
  WriteMapPgmYaml((dir / "map").string(), SmallMap());
  const std::string pgm = ReadBytes(dir / "map.pgm");
  ASSERT_EQ(pgm.rfind("P5\n", 0), 0u);
  // The last 12 bytes are the pixels, top row first: 0 205 205 254 | 0 0 254 254 | 205 254 254 205
  const std::string px = pgm.substr(pgm.size() - 12);
  const unsigned char expect[12] = {0, 205, 205, 254, 0, 0, 254, 254, 205, 254, 254, 205};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(static_cast<unsigned char>(px[i]), expect[i]) << i;

  const std::string yaml = ReadBytes(dir / "map.yaml");
  for (const char* key :
       {"image: map.pgm", "resolution: 0.1", "origin: [-1.25, 2.5, 0.0]", "negate: 0",
        "occupied_thresh: 0.65", "free_thresh: 0.196", "mode: trinary"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  const MapImage back = ReadMapYaml((dir / "map.yaml").string());
  EXPECT_EQ(back.width, 4);
  EXPECT_EQ(back.height, 3);
  EXPECT_DOUBLE_EQ(back.resolution, 0.1);
  EXPECT_DOUBLE_EQ(back.origin.x(), -1.25);
  EXPECT_DOUBLE_EQ(back.origin.y(), 2.5);
  const std::vector<std::int8_t> classes = {-1, 0, 0, -1, 100, 100, 0, 0, 100, -1, -1, 0};
  EXPECT_EQ(back.cells, classes);
  // No temporaries left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 2);
}

TEST(MapImage, ReadsHandWrittenRosYamlWithCommentsQuotesAndNegate) {
  const fs::path dir = TempDir("handwritten");
  // 2 x 1 ASCII PGM with a comment; negate 1 flips the interpretation.
  Spit(dir / "m.pgm", "P2\n# comment\n2 1\n255\n0 255\n");
  Spit(dir / "m.yaml",
       "# a nav2 map\nimage: \"m.pgm\"  # quoted\nresolution: 0.05\norigin: [ 1.0, -2.0, 0 ]\n"
       "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.25\n");
  const MapImage m = ReadMapYaml((dir / "m.yaml").string());
  ASSERT_EQ(m.width, 2);
  EXPECT_EQ(m.at(0, 0), 0);    // black, negated -> free
  EXPECT_EQ(m.at(1, 0), 100);  // white, negated -> occupied
  EXPECT_DOUBLE_EQ(m.origin.y(), -2.0);

  // Any YAML map_server accepts: a block-style origin list, quoted numbers, unknown keys,
  // a document marker.
  Spit(dir / "b.yaml",
       "---\nimage: 'm.pgm'\nresolution: \"0.05\"\norigin:\n  - 1.5\n  - -2.5\n  - 0.0\n"
       "extra:\n  nested: [1, 2]\nnegate: true\n");
  const MapImage b = ReadMapYaml((dir / "b.yaml").string());
  EXPECT_DOUBLE_EQ(b.resolution, 0.05);
  EXPECT_DOUBLE_EQ(b.origin.x(), 1.5);
  EXPECT_DOUBLE_EQ(b.origin.y(), -2.5);
  EXPECT_EQ(b.at(1, 0), 100);  // negate: true
}

TEST(MapImage, PngImageReadsBackWithTheSameClasses) {
  const fs::path dir = TempDir("png");
  const MapImage src = SmallMap();
  WriteMapPng((dir / "m.png").string(), src, {});
  Spit(dir / "m.yaml",
       "image: m.png\nresolution: 0.1\norigin: [-1.25, 2.5, 0.0]\nnegate: 0\n"
       "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const MapImage back = ReadMapYaml((dir / "m.yaml").string());
  const std::vector<std::int8_t> classes = {-1, 0, 0, -1, 100, 100, 0, 0, 100, -1, -1, 0};
  EXPECT_EQ(back.cells, classes);
}

TEST(MapImage, PngDrawsTrajectoryOverTheMap) {
  const fs::path dir = TempDir("pngtraj");
  MapImage m;
  m.resolution = 0.1;
  m.width = m.height = 20;
  m.cells.assign(400, 0);  // all free (white)
  // Horizontal trajectory at y = 1.05 m (row 10), loop closure segment at y = 0.35 m (row 3).
  WriteMapPng((dir / "t.png").string(), m, {{0.0, 1.05}, {2.0, 1.05}},
              {{Eigen::Vector2d(0.0, 0.35), Eigen::Vector2d(2.0, 0.35)}});
  const PngGray g = ReadPngGray((dir / "t.png").string());
  ASSERT_EQ(g.width, 20);
  ASSERT_EQ(g.height, 20);
  auto at = [&](int col, int row_from_bottom) {
    return g.pixels[static_cast<std::size_t>(19 - row_from_bottom) * 20 + col];
  };
  EXPECT_LT(at(5, 10), 200);  // blue line
  EXPECT_LT(at(5, 3), 200);   // red line
  EXPECT_EQ(at(5, 6), 255);   // untouched free cell
}

TEST(MapImage, BadInputThrowsParseErrorWithFileAndLine) {
  const fs::path dir = TempDir("bad");
  Spit(dir / "ok.pgm", "P5\n2 2\n255\n\xfe\xfe\xfe\xfe");
  auto expect_error = [&](const std::string& yaml, const std::string& needle) {
    Spit(dir / "b.yaml", yaml);
    try {
      ReadMapYaml((dir / "b.yaml").string());
      ADD_FAILURE() << "no error for:\n" << yaml;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("b.yaml:"), std::string::npos) << e.what();
    }
  };
  expect_error("resolution: 0.05\norigin: [0, 0, 0]\n", "missing key 'image'");
  expect_error("image: ok.pgm\nresolution: abc\norigin: [0, 0, 0]\n", "b.yaml:2: bad resolution");
  expect_error("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n", ":2: resolution must be");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0]\n", ":3: origin must have 3");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0.5]\n", ":3: rotated");
  expect_error("image: nope.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", ":1: map image not found");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nmode: weird\n",
               ":4: unknown mode");
  expect_error("image: ok.pgm\nimage: ok.pgm\n", ":2: duplicate key");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0\n", "bad YAML");
  expect_error("image: ok.pgm\nresolution: 0.05\n  origin: [0, 0, 0]\n", ":3: bad YAML");
  expect_error("", ":0: empty map YAML");
  expect_error("- image\n- ok.pgm\n", ":1: expected `key: value` lines");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: 0\n", ":3: origin must be a list");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, x, 0]\n", ":3: bad origin value 'x'");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, [1], 0]\n", ":3: bad origin value");
  expect_error("image: ok.pgm\nresolution: [0.05]\norigin: [0, 0, 0]\n", ":2: bad resolution");
  expect_error("image: ok.pgm\nresolution: .inf\norigin: [0, 0, 0]\n", ":2: bad resolution");
  expect_error("image: {a: 1}\nresolution: 0.05\norigin: [0, 0, 0]\n", ":1: image must be a");
  expect_error("image: ''\nresolution: 0.05\norigin: [0, 0, 0]\n", ":1: empty image path");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 2\n",
               ":4: negate must be 0 or 1");
  expect_error(
      "image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.5\n"
      "free_thresh: 0.6\n",
      ":5: need 0 <= free_thresh < occupied_thresh <= 1");
  expect_error("image: ok.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfree_thresh: abc\n",
               ":4: bad free_thresh 'abc'");

  // A truncated PGM names the image file.
  Spit(dir / "short.pgm", "P5\n10 10\n255\n\x01\x02");
  Spit(dir / "s.yaml", "image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
  try {
    ReadMapYaml((dir / "s.yaml").string());
    ADD_FAILURE() << "truncated PGM accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("short.pgm:0: PGM truncated"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadMapYaml((dir / "missing.yaml").string()), ParseError);
  MapImage inconsistent = SmallMap();
  inconsistent.cells.pop_back();
  EXPECT_THROW(WriteMapPgmYaml((dir / "x").string(), inconsistent), Error);
}

}  // namespace
}  // namespace slam2d
