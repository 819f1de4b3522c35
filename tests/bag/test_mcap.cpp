// SPDX-License-Identifier: MIT
// LogReader on MCAP bags written by @mcap/core with @foxglove/rosmsg2-serialization (CDR): the
// shipped office log converted gives the CARMEN reader's scan stream; bad files fail cleanly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bag_fixtures.h"
#include "file_bytes.h"
#include "scan_stream.h"
#include "shared_data.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/core/error.h"

namespace {

using slam2d::testing::ReadBytes;

namespace fs = std::filesystem;
using slam2d::LaserScan;
using slam2d::LogFormat;
using slam2d::LogReader;
using slam2d::testing::ExpectSameScans;
using slam2d::testing::Scans;

std::string ErrorOf(const fs::path& bag) {
  try {
    LogReader reader(bag.string());
    Scans(reader);
  } catch (const slam2d::Error& e) {
    return e.what();
  }
  return "";
}

void Write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

const std::string& OfficeLog() {
  static const std::string log = slam2d::testing::SourcePath("data/office/log.clf.gz").string();
  return log;
}

class OfficeMcap : public ::testing::TestWithParam<const char*> {};

TEST_P(OfficeMcap, GivesTheCarmenReadersScans) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const std::string variant = GetParam();
  const fs::path out = slam2d::testing::BagTempDir("mcap_" + variant) / "office";
  std::string args = " --max-scans 400 --compression ";
  args += variant == "none" || variant == "lz4" ? variant : "zstd";
  if (variant == "tf") args += " --odom-in-tf";
  if (variant == "folder") args += " --folder";
  const fs::path bag = variant == "folder" ? out : fs::path(out.string() + ".mcap");
  SLAM2D_WRITE_MCAP(OfficeLog() + " " + bag.string() + args);
  LogReader carmen(OfficeLog());
  LogReader ros(bag.string());
  EXPECT_EQ(ros.format(), LogFormat::kMcap);
  EXPECT_EQ(ros.scanMessages(), 400u);
  const std::vector<LaserScan> expected = Scans(carmen, 400);
  const std::vector<LaserScan> got = Scans(ros);
  ExpectSameScans(expected, got);

}

INSTANTIATE_TEST_SUITE_P(Variants, OfficeMcap,
                         ::testing::Values("none", "lz4", "zstd", "tf", "folder"));

TEST(Mcap, TruncatedCorruptOrUnknownCompressionIsAnErrorNamingTheFileAndOffset) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("mcap_bad");
  const fs::path plain = dir / "plain.mcap", zstd = dir / "zstd.mcap";
  SLAM2D_WRITE_MCAP(OfficeLog() + " " + plain.string() +
                    " --max-scans 100 --compression none --chunk-size 20000");
  SLAM2D_WRITE_MCAP(OfficeLog() + " " + zstd.string() +
                    " --max-scans 100 --compression zstd --chunk-size 20000");
  const std::string bytes = ReadBytes(plain);
  for (const std::size_t size :
       {std::size_t{5}, std::size_t{30}, bytes.size() / 2, bytes.size() - 9}) {
    const fs::path cut = dir / ("cut" + std::to_string(size) + ".mcap");
    Write(cut, bytes.substr(0, size));
    const std::string e = ErrorOf(cut);
    EXPECT_NE(e.find(cut.string() + ": byte offset "), std::string::npos) << size << ": " << e;
  }
  // One byte changed inside an uncompressed chunk's records: its CRC no longer matches.
  std::string flipped = bytes;
  flipped[bytes.size() / 3] = static_cast<char>(flipped[bytes.size() / 3] ^ 0x40);
  Write(dir / "flipped.mcap", flipped);
  const std::string crc = ErrorOf(dir / "flipped.mcap");
  EXPECT_NE(crc.find((dir / "flipped.mcap").string() + ": byte offset "), std::string::npos) << crc;
  EXPECT_NE(crc.find("chunk CRC mismatch"), std::string::npos) << crc;
  // A chunk compression slam2d does not know.
  std::string renamed = ReadBytes(zstd);
  const std::size_t at = renamed.find(std::string("\x04\x00\x00\x00zstd", 8));
  ASSERT_NE(at, std::string::npos);
  renamed[at + 7] = 'x';
  Write(dir / "renamed.mcap", renamed);
  const std::string unknown = ErrorOf(dir / "renamed.mcap");
  EXPECT_NE(unknown.find("unknown compression 'zstx' (slam2d reads none, lz4 and zstd)"),
            std::string::npos)
      << unknown;
}

TEST(Mcap, FolderWithoutMetadataOrAStorageFileIsAnError) {
  const fs::path dir = slam2d::testing::BagTempDir("mcap_folder");
  EXPECT_NE(
      ErrorOf(dir).find(dir.string() + ": a folder without metadata.yaml is not a rosbag2 bag"),
      std::string::npos);
  std::ofstream(dir / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  storage_identifier: mcap\n"
         "  relative_file_paths:\n    - a_0.mcap\n    - a_1.mcap\n";
  EXPECT_NE(ErrorOf(dir).find("metadata.yaml: storage file " + (dir / "a_0.mcap").string() +
                              " does not exist"),
            std::string::npos)
      << ErrorOf(dir);
}

}  // namespace
