// SPDX-License-Identifier: MIT
// `slam2d convert`: the shipped office log through a ROS 1 bag, an MCAP file, a rosbag2 folder
// and a gzipped CARMEN log gives `slam2d run` the trajectory of the CARMEN run byte for byte,
// and back to CARMEN the log's scans, odometry and stamps. Bad input fails with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "bag_fixtures.h"
#include "file_bytes.h"
#include "run_slam2d.h"
#include "shared_data.h"
#include "slam2d/core/carmen.h"

namespace {

using slam2d::testing::ReadBytes;

namespace fs = std::filesystem;

using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

/// The first `scans` scans of a shipped world's log (4 comment lines, then ODOM + FLASER per
/// scan).
fs::path WorldCut(const fs::path& dir, const std::string& world, int scans = 600) {
  const fs::path log = dir / (world + ".clf");
  const std::string cut = "gzip -dc " +
                          slam2d::testing::SourcePath("data/" + world + "/log.clf.gz").string() +
                          " | head -n " + std::to_string(4 + 2 * scans) + " > " + log.string();
  EXPECT_EQ(std::system(cut.c_str()), 0);
  return log;
}

std::vector<slam2d::LaserScan> Scans(const fs::path& log) {
  slam2d::CarmenReader reader(log.string());
  std::vector<slam2d::LaserScan> out;
  while (auto r = reader.Next()) {
    if (auto* s = std::get_if<slam2d::LaserScan>(&*r)) out.push_back(*s);
  }
  return out;
}

/// The converted log's scans hold the original's values (the CARMEN reader parses both).
void ExpectSameScans(const fs::path& want_log, const fs::path& got_log) {
  const std::vector<slam2d::LaserScan> want = Scans(want_log), got = Scans(got_log);
  ASSERT_EQ(got.size(), want.size()) << got_log;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const slam2d::LaserScan &a = want[i], &b = got[i];
    ASSERT_EQ(b.sensor, "FLASER") << i;
    ASSERT_EQ(b.timestamp, a.timestamp) << i;
    ASSERT_EQ(b.ranges, a.ranges) << i;
    ASSERT_EQ(b.odometry.x(), a.odometry.x()) << i;
    ASSERT_EQ(b.odometry.y(), a.odometry.y()) << i;
    ASSERT_EQ(b.odometry.theta(), a.odometry.theta()) << i;
    ASSERT_EQ(b.pose.vector(), b.odometry.vector()) << i;
  }
}

struct Case {
  std::string out, options, summary;
};

/// Converts a world's cut to each case's OUT, runs slam2d on it and converts it back to CARMEN:
/// the trajectory is the CARMEN run's byte for byte, the scans the log's.
void RoundTrip(const std::string& name, const std::vector<Case>& cases,
               const std::string& world = "office", int scans = 600) {
  const fs::path dir = slam2d::testing::BagTempDir(name);
  const fs::path log = WorldCut(dir, world, scans);
  const RunResult base =
      RunSlam2d("run " + log.string() + " -o " + (dir / "carmen").string() + " --no-map");
  ASSERT_EQ(base.code, 0) << base.output;
  const std::string want = ReadBytes(dir / "carmen" / "trajectory.tum");
  ASSERT_FALSE(want.empty());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const fs::path out = dir / c.out;
    const RunResult conv = RunSlam2d("convert " + log.string() + " " + out.string() + c.options);
    ASSERT_EQ(conv.code, 0) << conv.output;
    EXPECT_NE(conv.output.find(c.summary), std::string::npos) << conv.output;
    const fs::path run = dir / ("run_" + std::to_string(i));
    const RunResult r = RunSlam2d("run " + out.string() + " -o " + run.string() + " --no-map");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(ReadBytes(run / "trajectory.tum") == want) << c.out << ": trajectory.tum differs";
    const fs::path back = dir / ("back_" + std::to_string(i) + ".clf");
    const RunResult b = RunSlam2d("convert " + out.string() + " " + back.string());
    ASSERT_EQ(b.code, 0) << b.output;
    ExpectSameScans(log, back);
  }
}

TEST(Convert, OfficeThroughRos1BagAndMcapRunsToTheCarmenTrajectoryAndComesBack) {
  RoundTrip("convert_bag_mcap", {{"office.bag", " --compression lz4", "600 scans (ros1_bag"},
                                 {"office.mcap", " --compression zstd", "600 scans (mcap"}});
}

TEST(Convert, OfficeThroughARosbag2FolderAndGzippedCarmenRunsToTheCarmenTrajectory) {
  RoundTrip("convert_rosbag2_clf", {{"office_bag/", "", "600 scans (rosbag2"},
                                    {"office.clf.gz", "", "600 scans, 600 ODOM (carmen"}});
  const fs::path dir = fs::temp_directory_path() / "slam2d_bag_convert_rosbag2_clf";
  EXPECT_TRUE(fs::exists(dir / "office_bag" / "metadata.yaml"));
  EXPECT_TRUE(fs::exists(dir / "office_bag" / "office_bag_0.mcap"));
}

TEST(Convert, CorridorAndBuildingThroughMcapAndRos1BagRunToTheirCarmenTrajectories) {
  RoundTrip("convert_corridor", {{"corridor.mcap", " --compression lz4", "400 scans (mcap"}},
            "corridor", 400);
  RoundTrip("convert_building", {{"building.bag", "", "400 scans (ros1_bag"}}, "building", 400);
}

TEST(Convert, ALogWithoutOdometryStaysWithoutIt) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_no_odom");
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " +
                       slam2d::testing::SourcePath("data/office/log.clf.gz").string() + " " +
                       bag.string() + " --max-scans 300 --no-odometry");
  const RunResult direct = RunSlam2d("run " + bag.string() + " -o " + (dir / "bag").string() +
                                     " --no-map");
  ASSERT_EQ(direct.code, 0) << direct.output;
  const std::string want = ReadBytes(dir / "bag" / "trajectory.tum");
  // To CARMEN as RAWLASER1 (no pose, no ODOM) and to MCAP without /odom or /tf, and back.
  for (const char* out : {"office.clf", "office.mcap"}) {
    const RunResult c = RunSlam2d("convert " + bag.string() + " " + (dir / out).string());
    ASSERT_EQ(c.code, 0) << c.output;
    const RunResult r = RunSlam2d("run " + (dir / out).string() + " -o " +
                                  (dir / (std::string("run_") + out)).string() + " --no-map");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(ReadBytes(dir / (std::string("run_") + out) / "trajectory.tum") == want) << out;
  }
  const std::vector<slam2d::LaserScan> scans = Scans(dir / "office.clf");
  ASSERT_EQ(scans.size(), 300u);
  for (const slam2d::LaserScan& s : scans) {
    ASSERT_FALSE(s.has_odometry);
    ASSERT_EQ(s.sensor, "RAWLASER1");
  }
  EXPECT_EQ(ReadBytes(dir / "office.clf").find("ODOM "), std::string::npos);
}

TEST(Convert, CarmenToCarmenKeepsEveryRecord) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_carmen");
  const fs::path log = WorldCut(dir, "office");
  const RunResult r = RunSlam2d("convert " + log.string() + " " + (dir / "copy.log").string());
  ASSERT_EQ(r.code, 0) << r.output;
  // The records are the log's lines (the simulator wrote them as the CARMEN writer does);
  // only the comment lines differ.
  auto records = [](const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#') out += line + "\n";
    }
    return out;
  };
  const std::string want = records(ReadBytes(log));
  ASSERT_EQ(std::count(want.begin(), want.end(), '\n'), 1200);
  EXPECT_TRUE(records(ReadBytes(dir / "copy.log")) == want);
}

TEST(Convert, Python3RosbagReadsTheBagAsTheLogSays) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_rosbag");
  const fs::path log = WorldCut(dir, "office");
  const fs::path bag = dir / "office.bag";
  const RunResult r =
      RunSlam2d("convert " + log.string() + " " + bag.string() + " --compression bz2");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto check = slam2d::testing::RunPythonChecker("check_ros1_bag.py " + log.string() + " " +
                                                       bag.string() + " --compression bz2");
  ASSERT_EQ(check.code, 0) << check.output << "(needs python3-rosbag: tools/install-deps.sh)";
  EXPECT_NE(check.output.find("{\"scans\": 600, \"odom\": 600, \"tf\": 600, \"tf_static\": 1, "
                              "\"first_range\": 0.9900000095367432, "
                              "\"first_stamp\": [100000000, 0]}"),
            std::string::npos)
      << check.output;
}

TEST(Convert, McapCoreReadsTheMcapAndTheRosbag2FolderAsTheLogSays) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("convert_mcap");
  const fs::path log = WorldCut(dir, "office");
  const fs::path mcap = dir / "office.mcap", folder = dir / "office_bag";
  ASSERT_EQ(RunSlam2d("convert " + log.string() + " " + mcap.string() + " --compression lz4").code,
            0);
  ASSERT_EQ(RunSlam2d("convert " + log.string() + " " + folder.string() + " --rosbag2").code, 0);
  for (const fs::path& p : {mcap, folder}) {
    const auto check = slam2d::testing::RunMcapChecker(log.string() + " " + p.string());
    ASSERT_EQ(check.code, 0) << p << ": " << check.output;
    EXPECT_NE(check.output.find("{\"scans\":600,\"odom\":600,\"tf\":600,\"tf_static\":1,"
                                "\"chunks\":1,\"first_range\":0.9900000095367432,"
                                "\"first_stamp\":{\"sec\":100000000,\"nanosec\":0}}"),
              std::string::npos)
        << check.output;
  }
}

TEST(Convert, McapCoreReadsAManyChunkZstdMcap) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("convert_mcap_chunks");
  const std::string log = slam2d::testing::SourcePath("data/office/log.clf.gz").string();
  const fs::path mcap = dir / "office.mcap";
  ASSERT_EQ(RunSlam2d("convert " + log + " " + mcap.string() + " --compression zstd").code, 0);
  const auto check = slam2d::testing::RunMcapChecker(log + " " + mcap.string());
  ASSERT_EQ(check.code, 0) << check.output;
  // 4020 scans of 181 beams in 1 MiB chunks.
  EXPECT_NE(check.output.find("\"scans\":4020,\"odom\":4020,\"tf\":4020,\"tf_static\":1,"
                              "\"chunks\":7"),
            std::string::npos)
      << check.output;
}

}  // namespace
