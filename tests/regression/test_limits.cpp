// SPDX-License-Identifier: MIT
// Size limits: a line of a gigabyte, a scan claiming 10^9 beams, node ids beyond int64. Each
// is a clear ParseError, found before any allocation of that size. Complements
// tests/core/test_bad_input.cpp (small caps, FLASER 10^9 beams, id 2^63 - 1).
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "regression_util.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/line_reader.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {
namespace {

using regression::ExpectParseError;
using regression::PeakRssMiB;
using regression::WriteTemp;

constexpr std::uintmax_t kGiB = std::uintmax_t{1} << 30;

/// A sparse file of 1 GiB of NUL bytes and no newline: one line of a gigabyte, no disk used.
std::string GigabyteLinePlain() {
  const std::string path = WriteTemp("gigaline.txt", "VERTEX_SE2 ");
  std::filesystem::resize_file(path, kGiB);
  return path;
}

/// A gzip file that inflates to one line of 1 GiB ('x' repeated): 64 concatenated gzip members
/// of 16 MiB each (zlib reads multi-member files as one stream); about 1 MB on disk.
std::string GigabyteLineGzip() {
  const std::string path = WriteTemp("gigaline.clf.gz", "");
  const std::string member_path = path + ".member";
  const std::string block(std::size_t{16} << 20, 'x');
  gzFile member_file = gzopen(member_path.c_str(), "wb1");
  EXPECT_NE(member_file, nullptr);
  gzwrite(member_file, block.data(), static_cast<unsigned>(block.size()));
  gzclose(member_file);
  std::ifstream in(member_path, std::ios::binary);
  const std::string member((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream gz(path, std::ios::binary | std::ios::trunc);
  for (int i = 0; i < 64; ++i) gz << member;
  std::filesystem::remove(member_path);
  return path;
}

TEST(Limits, GigabyteLineInPlainFileIsRejectedWithBoundedMemory) {
  const std::string path = GigabyteLinePlain();
  const double rss_before = PeakRssMiB();
  EXPECT_EQ(ExpectParseError([&] { ReadGraph(path, GraphFormat::kG2o); }, "line longer than"), 1u);
  EXPECT_EQ(ExpectParseError([&] { ReadTum(path); }, "line longer than"), 1u);
  // The cap is 64 MiB; a reader that held the whole line would need 1024 MiB.
  EXPECT_LT(PeakRssMiB() - rss_before, 600.0);
  std::filesystem::remove(path);
}

TEST(Limits, GigabyteLineInGzipFileIsRejectedWithBoundedMemory) {
  const std::string path = GigabyteLineGzip();
  EXPECT_LT(std::filesystem::file_size(path), std::uintmax_t{8} << 20);
  const double rss_before = PeakRssMiB();
  EXPECT_EQ(ExpectParseError(
                [&] {
                  CarmenReader reader(path);
                  while (reader.Next()) {
                  }
                },
                "line longer than"),
            1u);
  EXPECT_LT(PeakRssMiB() - rss_before, 600.0);
  std::filesystem::remove(path);
}

TEST(Limits, LineReaderCapIsExactAndTheReaderStopsThere) {
  const std::string path = WriteTemp("cap.txt", std::string(100, 'a') + "\n" + std::string(101, 'b') + "\n");
  LineReader reader(path, 100);
  std::string line;
  ASSERT_TRUE(reader.Next(line));
  EXPECT_EQ(line.size(), 100u);
  EXPECT_EQ(ExpectParseError([&] { reader.Next(line); }, "longer than 100"), 2u);
}

void ReadLog(const std::string& path) {
  CarmenReadOptions options;
  options.flaser_max_range = 80.0;
  CarmenReader reader(path, options);
  while (reader.Next()) {
  }
}

TEST(Limits, BillionBeamScansOfEveryLaserMessageAreRejected) {
  const double rss_before = PeakRssMiB();
  // RLASER shares FLASER's parser, ROBOTLASER1 and RAWLASER1 the header parser.
  for (const std::string line :
       {"RLASER 1000000000 1 2 3\n",
        "ROBOTLASER1 0 -1.57 3.14 0.01 50 0.01 0 1000000000 1 2 3\n",
        "RAWLASER1 0 -1.57 3.14 0.01 50 0.01 0 1000000000 1 2 3\n",
        "RAWLASER2 0 -1.57 3.14 0.01 50 0.01 0 2 1 1 1000000000 1 2\n"}) {
    SCOPED_TRACE(line);
    const std::string path = WriteTemp("beams.clf", line);
    EXPECT_EQ(ExpectParseError([&] { ReadLog(path); }, "count"), 1u);
  }
  EXPECT_LT(PeakRssMiB() - rss_before, 64.0);
}

TEST(Limits, BeamCountsThatOverflowOrAreNegativeAreRejected) {
  for (const std::string count : {"18446744073709551616", "99999999999999999999999", "-1", "1e9", "0x10"}) {
    SCOPED_TRACE(count);
    const std::string path = WriteTemp("count.clf", "FLASER " + count + " 1 2 3 4 5 6 7 8 9 10 h 11\n");
    EXPECT_EQ(ExpectParseError([&] { ReadLog(path); }, "beam count"), 1u);
  }
}

TEST(Limits, NodeIdsOfTwoToTheSixtyThreeAndBeyondAreRejected) {
  const std::string big = "9223372036854775808";  // 2^63: does not fit int64
  const std::vector<std::pair<GraphFormat, std::string>> cases = {
      {GraphFormat::kG2o, "VERTEX_SE2 " + big + " 0 0 0\n"},
      {GraphFormat::kG2o, "VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 " + big + " 1 0 0 1 0 0 1 0 1\n"},
      {GraphFormat::kG2o, "VERTEX_SE2 0 0 0 0\nFIX " + big + "\n"},
      {GraphFormat::kG2o, "VERTEX_SE2 -9223372036854775809 0 0 0\n"},
      {GraphFormat::kG2o, "VERTEX_SE2 -1 0 0 0\n"},
      {GraphFormat::kToro, "VERTEX2 " + big + " 0 0 0\n"},
      {GraphFormat::kToro, "EDGE2 0 " + big + " 1 0 0 1 0 1 1 0 0\n"},
      {GraphFormat::kIsam, "ODOMETRY 0 " + big + " 1 0 0 1 0 0 1 0 1\n"},
  };
  for (const auto& [format, text] : cases) {
    SCOPED_TRACE(text);
    const std::string path = WriteTemp("id.graph", text);
    const std::size_t line = ExpectParseError([&, f = format] { ReadGraph(path, f); }, "id");
    EXPECT_EQ(line, static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')));
  }
}

}  // namespace
}  // namespace slam2d
