// SPDX-License-Identifier: MIT
// `slam2d convert` on bad input: an unknown output name, an unwritable output, a bad input line,
// a compression the format has not, an existing folder. Each exits non-zero with a message
// naming the file, and leaves nothing behind (no output, no temporary).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bag_fixtures.h"
#include "run_slam2d.h"
#include "shared_data.h"

namespace {

namespace fs = std::filesystem;

using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

/// The office log's first 20 scans, with `bad` in place of line 30 when not empty.
fs::path SmallLog(const fs::path& dir, const std::string& bad = "") {
  const fs::path log = dir / (bad.empty() ? "small.clf" : "bad.clf");
  const std::string cut = "gzip -dc " +
                          slam2d::testing::SourcePath("data/office/log.clf.gz").string() +
                          " | head -n 44 > " + log.string();
  EXPECT_EQ(std::system(cut.c_str()), 0);
  if (!bad.empty()) {
    const std::string edit = "sed -i '30s/.*/" + bad + "/' " + log.string();
    EXPECT_EQ(std::system(edit.c_str()), 0);
  }
  return log;
}

/// Only the input is left in `dir`: no output, no temporary.
void ExpectOnly(const fs::path& dir, std::size_t files) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++n;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(n, files);
}

void ExpectFailure(const std::string& args, const std::string& message) {
  const RunResult r = RunSlam2d("convert " + args);
  EXPECT_EQ(r.code, 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << args << "\n" << r.output;
}

TEST(ConvertErrors, UnknownOutputNameIsRefused) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_bad_name");
  const fs::path log = SmallLog(dir);
  const std::string out = (dir / "out.txt").string();
  ExpectFailure(log.string() + " " + out,
                "slam2d: error: " + out + ": unknown output format: name it .bag (ROS 1), .mcap");
  ExpectOnly(dir, 1);
}

TEST(ConvertErrors, UnwritableOutputIsReported) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_unwritable");
  const fs::path log = SmallLog(dir);
  for (const char* name : {"none/out.bag", "none/out.mcap", "none/out.clf", "none/out/"}) {
    const std::string out = (dir / name).string();
    const std::string shown = out.back() == '/' ? out.substr(0, out.size() - 1) : out;
    ExpectFailure(log.string() + " " + out, "slam2d: error: cannot write " + shown);
  }
  ExpectOnly(dir, 1);
}

TEST(ConvertErrors, ABadInputLineNamesItsLineAndWritesNothing) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_bad_line");
  const fs::path log = SmallLog(dir, "FLASER 181 1.0 2.0");
  for (const char* name : {"out.bag", "out.mcap", "out.clf.gz", "out/"}) {
    ExpectFailure(log.string() + " " + (dir / name).string(),
                  "slam2d: error: " + log.string() + ":30: FLASER with 181 beams needs 192 fields");
  }
  ExpectOnly(dir, 1);
}

TEST(ConvertErrors, ACompressionTheFormatHasNotIsRefused) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_bad_compression");
  const fs::path log = SmallLog(dir);
  const std::string mcap = (dir / "out.mcap").string(), bag = (dir / "out.bag").string();
  ExpectFailure(log.string() + " " + mcap + " --compression bz2",
                mcap + ": unknown compression 'bz2' for an MCAP file (none, lz4 or zstd)");
  ExpectFailure(log.string() + " " + bag + " --compression zstd",
                bag + ": unknown compression 'zstd' for a ROS 1 bag (none, bz2 or lz4)");
  ExpectFailure(log.string() + " " + (dir / "o.clf").string() + " --compression lz4",
                "a CARMEN log has no compression option (name it .gz)");
  ExpectOnly(dir, 1);
}

TEST(ConvertErrors, AnExistingFolderIsNotOverwrittenButAnEmptyOneIsFilled) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_folder");
  const fs::path log = SmallLog(dir);
  fs::create_directories(dir / "full");
  std::ofstream(dir / "full" / "keep.txt") << "mine\n";
  ExpectFailure(log.string() + " " + (dir / "full").string() + " --rosbag2",
                (dir / "full").string() + ": exists and is not an empty folder");
  EXPECT_TRUE(fs::exists(dir / "full" / "keep.txt"));
  fs::create_directories(dir / "empty");
  const RunResult r = RunSlam2d("convert " + log.string() + " " + (dir / "empty").string() + "/");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "empty" / "metadata.yaml"));
  EXPECT_TRUE(fs::exists(dir / "empty" / "empty_0.mcap"));
  ExpectOnly(dir, 3);
}

TEST(ConvertErrors, ABadInputBagIsReportedWithItsOffset) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_bad_bag");
  const fs::path log = SmallLog(dir);
  const fs::path bag = dir / "good.mcap";
  ASSERT_EQ(RunSlam2d("convert " + log.string() + " " + bag.string()).code, 0);
  const std::uintmax_t size = fs::file_size(bag);
  fs::resize_file(bag, size / 2);
  ExpectFailure(bag.string() + " " + (dir / "out.bag").string(),
                "slam2d: error: " + bag.string() + ": byte offset ");
  ExpectOnly(dir, 2);
}

}  // namespace
