// SPDX-License-Identifier: MIT
// LogReader on rosbag2 SQLite bags (.db3) written by Python's sqlite3 in the schemas of three
// ROS 2 releases, holding the CDR payloads @foxglove/rosmsg2-serialization wrote into an MCAP
// file (tests/bag/mcap_to_db3.py): the shipped office log gives the CARMEN reader's scan stream,
// as one file and split into several (MCAP too); bad files fail naming the file and the row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "bag_fixtures.h"
#include "scan_stream.h"
#include "shared_data.h"
#include "slam2d/bag/log_reader.h"
#include "slam2d/core/error.h"

namespace {

namespace fs = std::filesystem;
using slam2d::LaserScan;
using slam2d::LogFormat;
using slam2d::LogReader;
using slam2d::testing::ExpectSameScans;
using slam2d::testing::Scans;

std::string ErrorOf(const fs::path& bag, const slam2d::BagReadOptions& options = {}) {
  try {
    LogReader reader(bag.string(), {.carmen = {}, .bag = options});
    Scans(reader);
  } catch (const slam2d::Error& e) {
    return e.what();
  }
  return "";
}

const std::string& OfficeLog() {
  static const std::string log = slam2d::testing::SourcePath("data/office/log.clf.gz").string();
  return log;
}

/// The office log's first `scans` scans as an uncompressed MCAP file in `dir`.
fs::path OfficeMcap(const fs::path& dir, int scans) {
  const fs::path mcap = dir / "office.mcap";
  const std::string args = OfficeLog() + " " + mcap.string() + " --compression none --max-scans " +
                           std::to_string(scans);
  EXPECT_TRUE(slam2d::testing::RunMcapFixture(args)) << args;
  return mcap;
}

#define SLAM2D_WRITE_DB3(args) SLAM2D_WRITE_FIXTURE("mcap_to_db3.py " + (args))

class OfficeDb3 : public ::testing::TestWithParam<const char*> {};

TEST_P(OfficeDb3, GivesTheCarmenReadersScans) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const std::string schema = GetParam();
  const fs::path dir = slam2d::testing::BagTempDir("db3_" + schema);
  const fs::path mcap = OfficeMcap(dir, 400);
  const fs::path db3 = dir / "office.db3";
  SLAM2D_WRITE_DB3(mcap.string() + " " + db3.string() + " --schema " + schema);
  LogReader carmen(OfficeLog());
  LogReader ros(db3.string());
  EXPECT_EQ(ros.format(), LogFormat::kSqlite);
  EXPECT_EQ(ros.formatName(), "rosbag2_sqlite3");
  EXPECT_EQ(ros.scanMessages(), 400u);
  ExpectSameScans(Scans(carmen, 400), Scans(ros));
  EXPECT_EQ(ros.chosen().odom_topic, "/odom");
  EXPECT_EQ(ros.chosen().base_frame, "base_link");
}

INSTANTIATE_TEST_SUITE_P(Schemas, OfficeDb3, ::testing::Values("foxy", "humble", "iron"));

TEST(Db3, SplitFolderIsReadAsOneBagInOrder) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("db3_split");
  const fs::path mcap = OfficeMcap(dir, 300);
  const fs::path folder = dir / "office_split";
  SLAM2D_WRITE_DB3(mcap.string() + " " + folder.string() + " --folder --split 3");
  ASSERT_TRUE(fs::exists(folder / "office_split_2.db3"));
  LogReader carmen(OfficeLog());
  LogReader ros(folder.string());
  EXPECT_EQ(ros.formatName(), "rosbag2_sqlite3");
  EXPECT_EQ(ros.scanMessages(), 300u);  // the topic's counts of the three files
  ExpectSameScans(Scans(carmen, 300), Scans(ros));
}

TEST(Db3, SplitMcapFolderIsReadAsOneBagInOrder) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("mcap_split");
  // The office log: 4 comment lines, then ODOM + FLASER per scan; 150 scans per file.
  const std::string log = OfficeLog();
  const fs::path a = dir / "a.clf", b = dir / "b.clf";
  ASSERT_EQ(std::system(("gzip -dc " + log + " | head -n 304 > " + a.string()).c_str()), 0);
  ASSERT_EQ(std::system(("gzip -dc " + log + " | sed -n 305,604p > " + b.string()).c_str()), 0);
  const fs::path folder = dir / "bag";
  fs::create_directories(folder);
  SLAM2D_WRITE_MCAP(a.string() + " " + (folder / "bag_0.mcap").string() + " --compression zstd");
  SLAM2D_WRITE_MCAP(b.string() + " " + (folder / "bag_1.mcap").string() + " --compression lz4");
  std::ofstream(folder / "metadata.yaml")
      << "rosbag2_bagfile_information:\n  storage_identifier: mcap\n"
         "  relative_file_paths:\n    - bag_0.mcap\n    - bag_1.mcap\n";
  LogReader carmen(OfficeLog());
  LogReader ros(folder.string());
  EXPECT_EQ(ros.formatName(), "rosbag2_mcap");
  EXPECT_EQ(ros.scanMessages(), 300u);
  ExpectSameScans(Scans(carmen, 300), Scans(ros));
}

TEST(Db3, BadDatabaseIsAnErrorNamingTheFileAndWhatIsWrong) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("db3_bad");
  const fs::path mcap = OfficeMcap(dir, 40);
  auto broken = [&](const std::string& how) {
    const fs::path db3 = dir / ((how.empty() ? "good" : how) + ".db3");
    EXPECT_TRUE(slam2d::testing::RunFixture("mcap_to_db3.py " + mcap.string() + " " + db3.string() +
                                            (how.empty() ? "" : " --break " + how)));
    return db3;
  };
  const fs::path row = broken("short-row");
  EXPECT_NE(ErrorOf(row).find(row.string() + ": row id 21: /scan message: CDR: "),
            std::string::npos)
      << ErrorOf(row);
  const fs::path orphan = broken("orphan");
  EXPECT_NE(ErrorOf(orphan).find(orphan.string() + ": row id 21: message on topic id 99, " +
                                 "which the topics table does not define"),
            std::string::npos)
      << ErrorOf(orphan);
  const fs::path none = broken("no-messages");
  EXPECT_NE(ErrorOf(none).find(none.string() + ": not a rosbag2 database: no 'messages' table " +
                               "(tables: metadata, schema, topics)"),
            std::string::npos)
      << ErrorOf(none);
  const fs::path other = broken("not-rosbag2");
  EXPECT_NE(ErrorOf(other).find(other.string() + ": not a rosbag2 database: no 'topics' table"),
            std::string::npos)
      << ErrorOf(other);
  const fs::path typed = broken("scan-type");
  slam2d::BagReadOptions scan;
  scan.scan_topic = "/scan";
  EXPECT_NE(ErrorOf(typed, scan)
                .find(typed.string() + ": topic /scan holds std_msgs/String, " +
                      "not sensor_msgs/LaserScan"),
            std::string::npos)
      << ErrorOf(typed, scan);
  // Truncated: the header's page count says how long the file should be.
  const fs::path good = broken("");
  std::ifstream in(good, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  for (const std::size_t size : {std::size_t{50}, bytes.size() / 2, bytes.size() - 1}) {
    const fs::path cut = dir / ("cut" + std::to_string(size) + ".db3");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(size));
    const std::string e = ErrorOf(cut);
    EXPECT_NE(e.find(cut.string() + ": byte offset "), std::string::npos) << size << ": " << e;
    EXPECT_NE(e.find(size == 50 ? "not an SQLite database" : "SQLite database is truncated"),
              std::string::npos)
        << e;
  }
}

TEST(Db3, FolderMetadataMustNameReadableStorage) {
  const fs::path dir = slam2d::testing::BagTempDir("db3_folder");
  const std::string head = "rosbag2_bagfile_information:\n  storage_identifier: ";
  auto error_with = [&](const std::string& metadata) {
    std::ofstream(dir / "metadata.yaml") << metadata;
    return ErrorOf(dir);
  };
  const std::string meta = (dir / "metadata.yaml").string();
  EXPECT_NE(error_with(head + "sqlite3\n  relative_file_paths:\n    - a_0.db3\n    - a_1.db3\n")
                .find(meta + ": storage file " + (dir / "a_0.db3").string() + " does not exist"),
            std::string::npos);
  std::ofstream(dir / "a_0.db3") << "#ROSBAG V2.0\n";
  EXPECT_NE(error_with(head + "sqlite3\n  relative_file_paths:\n    - a_0.db3\n")
                .find((dir / "a_0.db3").string() + ": not an SQLite file, as metadata.yaml's " +
                      "storage_identifier sqlite3 says"),
            std::string::npos);
  EXPECT_NE(error_with(head + "sqlite3\n  relative_file_paths:\n    - a_0.db3\n" +
                       "  compression_format: zstd\n  compression_mode: FILE\n")
                .find(meta + ": the bag is compressed (compression_format zstd, mode FILE)"),
            std::string::npos);
  EXPECT_NE(error_with(head + "cassandra\n  relative_file_paths:\n    - a_0.db3\n")
                .find(meta + ": storage_identifier 'cassandra' is neither mcap nor sqlite3"),
            std::string::npos);
}

}  // namespace
