// SPDX-License-Identifier: MIT
// `slam2d run` and `slam2d map` on a ROS 1 bag written by python3-rosbag from the shipped office
// log: the same outputs, byte for byte, as on the CARMEN log; a bad bag fails cleanly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bag_fixtures.h"
#include "file_bytes.h"
#include "run_slam2d.h"
#include "shared_data.h"
#include "slam2d/core/trajectory.h"

namespace {

using slam2d::testing::ReadBytes;

namespace fs = std::filesystem;

using slam2d::testing::RunResult;
using slam2d::testing::RunSlam2d;

TEST(BagCli, RunAndMapOnABagGiveTheCarmenOutputsByteForByte) {
  const fs::path dir = slam2d::testing::BagTempDir("cli");
  // The first 600 scans of the office world (4 comment lines, then ODOM + FLASER per scan).
  const fs::path log = dir / "office.clf";
  const std::string cut = "gzip -dc " +
                          slam2d::testing::SourcePath("data/office/log.clf.gz").string() +
                          " | head -n 1204 > " + log.string();
  ASSERT_EQ(std::system(cut.c_str()), 0);
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " + log.string() + " " + bag.string() +
                       " --compression lz4");
  const RunResult a = RunSlam2d("run " + log.string() + " -o " + (dir / "carmen").string());
  ASSERT_EQ(a.code, 0) << a.output;
  const RunResult b = RunSlam2d("run " + bag.string() + " -o " + (dir / "bag").string());
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_NE(
      b.output.find("ros1_bag (lz4), scan topic /scan, odometry /odom (odom -> base_link)"),
      std::string::npos)
      << b.output;
  const nlohmann::json report = nlohmann::json::parse(ReadBytes(dir / "bag" / "report.json"));
  EXPECT_EQ(report["input_format"], "ros1_bag");
  EXPECT_EQ(report["input_compression"], "lz4");
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir / "carmen" / "report.json"))["input_format"],
            "carmen_log");
  for (const char* f : {"trajectory.tum", "graph.g2o", "keyframes.tum", "map.pgm", "map.yaml"}) {
    const std::string want = ReadBytes(dir / "carmen" / f);
    ASSERT_FALSE(want.empty()) << f;
    EXPECT_TRUE(ReadBytes(dir / "bag" / f) == want) << f << " differs";
  }
  // `slam2d map` places the bag's scans by the same trajectory.
  const std::string traj = (dir / "carmen" / "trajectory.tum").string();
  ASSERT_EQ(
      RunSlam2d("map " + log.string() + " " + traj + " -o " + (dir / "m_carmen").string()).code, 0);
  const RunResult m =
      RunSlam2d("map " + bag.string() + " " + traj + " -o " + (dir / "m_bag").string());
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_TRUE(ReadBytes(dir / "m_bag.pgm") == ReadBytes(dir / "m_carmen.pgm"));
}

TEST(BagCli, RunOnARosbag2McapFolderFollowsTheCarmenRun) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("cli_mcap");
  const fs::path log = dir / "office.clf";
  const std::string cut = "gzip -dc " +
                          slam2d::testing::SourcePath("data/office/log.clf.gz").string() +
                          " | head -n 1204 > " + log.string();
  ASSERT_EQ(std::system(cut.c_str()), 0);
  const fs::path bag = dir / "office_bag";
  SLAM2D_WRITE_MCAP(log.string() + " " + bag.string() + " --compression zstd --folder");
  const RunResult a =
      RunSlam2d("run " + log.string() + " -o " + (dir / "carmen").string() + " --no-map");
  ASSERT_EQ(a.code, 0) << a.output;
  const RunResult b =
      RunSlam2d("run " + bag.string() + " -o " + (dir / "mcap").string() + " --no-map");
  ASSERT_EQ(b.code, 0) << b.output;
  EXPECT_NE(b.output.find("mcap, scan topic /scan, odometry /odom (odom -> base_link)"),
            std::string::npos)
      << b.output;
  // The headings went through quaternions written with JavaScript's atan2, so some differ by an
  // ulp; the pipeline's discrete choices (voxels, gates) turn that into centimetres, not more.
  const slam2d::Trajectory ta = slam2d::ReadTum((dir / "carmen" / "trajectory.tum").string());
  const slam2d::Trajectory tb = slam2d::ReadTum((dir / "mcap" / "trajectory.tum").string());
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_EQ(ta.size(), 600u);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    ASSERT_EQ(ta[i].timestamp, tb[i].timestamp) << i;
    sum2 += (ta[i].pose.translation() - tb[i].pose.translation()).squaredNorm();
  }
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(ta.size())), 0.05);
  const RunResult info = RunSlam2d("info --json " + bag.string());
  ASSERT_EQ(info.code, 0) << info.output;
  const nlohmann::json j = nlohmann::json::parse(info.output);
  EXPECT_EQ(j["type"], "mcap");
  EXPECT_EQ(j["topics"]["/scan"]["count"], 600);
  EXPECT_EQ(j["topics"]["/odom"]["frame"], "odom -> base_link");
}

TEST(BagCli, ABagWithoutOdometryIsTrackedByConstantVelocityAndSaysSo) {
  const fs::path dir = slam2d::testing::BagTempDir("cli_no_odom");
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " +
                       slam2d::testing::SourcePath("data/office/log.clf.gz").string() + " " +
                       bag.string() + " --max-scans 300 --no-odometry");
  const RunResult r = RunSlam2d("run " + bag.string() + " -o " + (dir / "out").string() +
                                " --no-map");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ros1_bag, scan topic /scan, no odometry (base base_link)"),
            std::string::npos)
      << r.output;
  const nlohmann::json j = nlohmann::json::parse(ReadBytes(dir / "out" / "report.json"));
  EXPECT_EQ(j["scans"], 300);
  EXPECT_EQ(j["tracking"]["scans_predicted_by_constant_velocity"], 299);
  EXPECT_EQ(j["input_topics"]["odometry"], "none");
  EXPECT_EQ(j["input_topics"]["base_frame"], "base_link");
  const std::vector<std::string> w = j["warnings"].get<std::vector<std::string>>();
  EXPECT_TRUE(std::any_of(w.begin(), w.end(), [](const std::string& s) {
    return s.find("no odometry") != std::string::npos;
  }));
}

TEST(BagCli, RunOnADb3GivesTheMcapRunByteForByte) {
  SLAM2D_REQUIRE_MCAP_FIXTURE();
  const fs::path dir = slam2d::testing::BagTempDir("cli_db3");
  const fs::path log = dir / "office.clf";
  const std::string cut = "gzip -dc " +
                          slam2d::testing::SourcePath("data/office/log.clf.gz").string() +
                          " | head -n 1204 > " + log.string();
  ASSERT_EQ(std::system(cut.c_str()), 0);
  const fs::path mcap = dir / "office.mcap", db3 = dir / "office.db3";
  SLAM2D_WRITE_MCAP(log.string() + " " + mcap.string() + " --compression none");
  SLAM2D_WRITE_FIXTURE("mcap_to_db3.py " + mcap.string() + " " + db3.string());
  const RunResult a =
      RunSlam2d("run " + mcap.string() + " -o " + (dir / "mcap").string() + " --no-map");
  ASSERT_EQ(a.code, 0) << a.output;
  const RunResult b =
      RunSlam2d("run " + db3.string() + " -o " + (dir / "db3").string() + " --no-map");
  ASSERT_EQ(b.code, 0) << b.output;
  for (const char* f : {"trajectory.tum", "graph.g2o", "keyframes.tum"}) {
    const std::string want = ReadBytes(dir / "mcap" / f);
    ASSERT_FALSE(want.empty()) << f;
    EXPECT_TRUE(ReadBytes(dir / "db3" / f) == want) << f << " differs";
  }
  // And so within the MCAP test's tolerance of the CARMEN run (headings an ulp apart).
  const RunResult c =
      RunSlam2d("run " + log.string() + " -o " + (dir / "carmen").string() + " --no-map");
  ASSERT_EQ(c.code, 0) << c.output;
  const slam2d::Trajectory ta = slam2d::ReadTum((dir / "carmen" / "trajectory.tum").string());
  const slam2d::Trajectory tb = slam2d::ReadTum((dir / "db3" / "trajectory.tum").string());
  ASSERT_EQ(ta.size(), tb.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    sum2 += (ta[i].pose.translation() - tb[i].pose.translation()).squaredNorm();
  }
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(ta.size())), 0.05);
  const nlohmann::json r = nlohmann::json::parse(ReadBytes(dir / "db3" / "report.json"));
  EXPECT_EQ(r["input_format"], "rosbag2_sqlite3");
  EXPECT_FALSE(r.contains("input_compression"));
  EXPECT_EQ(r["input_topics"],
            nlohmann::json({{"scan_topic", "/scan"}, {"odometry", "/odom"},
                            {"odom_frame", "odom"}, {"base_frame", "base_link"}}));
  EXPECT_EQ(nlohmann::json::parse(ReadBytes(dir / "mcap" / "report.json"))["input_format"], "mcap");
  // A bad message: exit 1 naming the file and the row, no outputs.
  const fs::path bad = dir / "bad.db3";
  SLAM2D_WRITE_FIXTURE("mcap_to_db3.py " + mcap.string() + " " + bad.string() +
                       " --break short-row");
  const RunResult e = RunSlam2d("run " + bad.string() + " -o " + (dir / "bad").string());
  EXPECT_EQ(e.code, 1) << e.output;
  EXPECT_NE(e.output.find("slam2d: error: " + bad.string() + ": row id 21: /scan message: CDR"),
            std::string::npos)
      << e.output;
  EXPECT_FALSE(fs::exists(dir / "bad" / "trajectory.tum"));
}

TEST(BagCli, ConfigInputKeysPickTheTopicsAndTheCommandLineOverridesThem) {
  const fs::path dir = slam2d::testing::BagTempDir("cli_config_topics");
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " +
                       slam2d::testing::SourcePath("data/office/log.clf.gz").string() + " " +
                       bag.string() + " --max-scans 150");
  const fs::path config = dir / "topics.yaml";
  std::ofstream(config) << "input:\n  scan_topic: /base_scan\n  odom_topic: /odom\n"
                           "  base_frame: base_link\n";
  const std::string run = "run " + bag.string() + " --no-map --config " + config.string();
  const RunResult file = RunSlam2d(run + " -o " + (dir / "file").string());
  EXPECT_EQ(file.code, 1);
  EXPECT_NE(file.output.find(bag.string() + ": no topic /base_scan"), std::string::npos)
      << file.output;
  const RunResult cli = RunSlam2d(run + " -o " + (dir / "cli").string() + " --scan-topic /scan");
  ASSERT_EQ(cli.code, 0) << cli.output;
  const nlohmann::json j = nlohmann::json::parse(ReadBytes(dir / "cli" / "report.json"));
  EXPECT_EQ(j["input_topics"]["scan_topic"], "/scan");
  EXPECT_EQ(j["input_topics"]["odometry"], "/odom");
  EXPECT_EQ(j["input_compression"], "none");
}

TEST(BagCli, TopicOptionsPickAmongSeveralScanTopics) {
  const fs::path dir = slam2d::testing::BagTempDir("cli_topics");
  const fs::path bag = dir / "two.bag";
  SLAM2D_WRITE_FIXTURE("ros1_bag_cases.py two_scans " + bag.string());
  const std::string map = " --poses-from-log -o " + (dir / "m").string();
  const RunResult ambiguous = RunSlam2d("map " + bag.string() + map);
  EXPECT_EQ(ambiguous.code, 1);
  EXPECT_NE(
      ambiguous.output.find(
          "several sensor_msgs/LaserScan topics (/scan, /scan2): choose one with --scan-topic"),
      std::string::npos)
      << ambiguous.output;
  const RunResult chosen =
      RunSlam2d("map " + bag.string() + map + " --scan-topic /scan2 --odom-topic /odom");
  EXPECT_EQ(chosen.code, 0) << chosen.output;
  EXPECT_NE(chosen.output.find("matched 20 of 20 scans"), std::string::npos) << chosen.output;
  const RunResult wrong = RunSlam2d("map " + bag.string() + map + " --scan-topic /odom");
  EXPECT_EQ(wrong.code, 1);
  EXPECT_NE(wrong.output.find("topic /odom holds nav_msgs/Odometry, not sensor_msgs/LaserScan"),
            std::string::npos)
      << wrong.output;
}

TEST(BagCli, TruncatedBagExitsNonZeroNamingTheFile) {
  const fs::path dir = slam2d::testing::BagTempDir("cli_bad");
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " +
                       slam2d::testing::SourcePath("data/office/log.clf.gz").string() + " " +
                       bag.string() + " --max-scans 100");
  const std::string bytes = ReadBytes(bag);
  const fs::path cut = dir / "cut.bag";
  std::ofstream(cut, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  const RunResult r = RunSlam2d("run " + cut.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("slam2d: error: " + cut.string() + ": byte offset "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "trajectory.tum"));
}

TEST(BagCli, InfoListsTopicsRatesFramesAndTheTfTree) {
  const fs::path dir = slam2d::testing::BagTempDir("cli_info");
  const fs::path bag = dir / "tf.bag";
  SLAM2D_WRITE_FIXTURE("ros1_bag_cases.py tf " + bag.string());
  const RunResult r = RunSlam2d("info --json " + bag.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["type"], "ros1_bag");
  // The fixture: 20 scans every 0.1 s in frame "laser", 21 /tf messages, one /tf_static.
  EXPECT_EQ(j["topics"]["/scan"]["type"], "sensor_msgs/LaserScan");
  EXPECT_EQ(j["topics"]["/scan"]["count"], 20);
  EXPECT_NEAR(j["topics"]["/scan"]["rate_hz"].get<double>(), 10.0, 1e-6);
  EXPECT_EQ(j["topics"]["/scan"]["frame"], "laser");
  EXPECT_EQ(j["topics"]["/tf"]["count"], 21);
  EXPECT_EQ(j["topics"]["/tf_static"]["count"], 1);
  const std::vector<std::string> tree = j["tf_tree"].get<std::vector<std::string>>();
  for (const char* edge : {"map -> odom (moving, 21)", "odom -> base_footprint (moving, 21)",
                           "base_footprint -> base_link (static)", "base_link -> laser (static)"}) {
    EXPECT_NE(std::find(tree.begin(), tree.end(), edge), tree.end()) << edge;
  }
  const RunResult text = RunSlam2d("info " + bag.string());
  EXPECT_NE(text.output.find("    map\n      odom (moving, 21 transforms)\n        base_footprint"),
            std::string::npos)
      << text.output;
}

}  // namespace
