// SPDX-License-Identifier: MIT
// LogReader on ROS 1 bags written by python3-rosbag: the shipped office log converted gives
// the CARMEN reader's scan stream exactly; small bags with known contents check odometry
// interpolation, the extrinsic, tf chains, topic choice and every kind of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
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
using slam2d::testing::BagTempDir;

slam2d::BagReadOptions Topics(std::string scan, std::string odom = "") {
  return {std::move(scan), std::move(odom), "", ""};
}

fs::path CaseBag(const std::string& name) {
  // One folder per test: ctest runs tests in parallel, and two may use the same case.
  const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  const fs::path bag = BagTempDir("case_" + test) / (name + ".bag");
  EXPECT_TRUE(slam2d::testing::RunFixture("ros1_bag_cases.py " + name + " " + bag.string()));
  return bag;
}

std::string ErrorOf(const fs::path& bag, const slam2d::BagReadOptions& options = {}) {
  try {
    LogReader reader(bag.string(), {.carmen = {}, .bag = options});
    Scans(reader);
  } catch (const slam2d::Error& e) {
    return e.what();
  }
  return "";
}

class OfficeBag : public ::testing::TestWithParam<const char*> {};

TEST_P(OfficeBag, GivesTheCarmenReadersScansExactly) {
  const std::string log = slam2d::testing::SourcePath("data/office/log.clf.gz").string();
  const fs::path bag = BagTempDir(std::string("office_") + GetParam()) / "office.bag";
  const std::string tf = std::string(GetParam()) == "tf" ? " --odom-in-tf" : "";
  const std::string compression = tf.empty() ? GetParam() : "bz2";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " + log + " " + bag.string() + " --max-scans 400" +
                       " --compression " + compression + tf);
  LogReader carmen(log);
  LogReader ros(bag.string());
  EXPECT_EQ(carmen.format(), LogFormat::kCarmen);
  EXPECT_EQ(ros.format(), LogFormat::kRos1Bag);
  EXPECT_EQ(ros.scanMessages(), 400u);
  const std::vector<LaserScan> expected = Scans(carmen, 400);
  const std::vector<LaserScan> got = Scans(ros);
  ExpectSameScans(expected, got);

  EXPECT_EQ(ros.skippedScans(), 0u);
}

INSTANTIATE_TEST_SUITE_P(Compression, OfficeBag, ::testing::Values("none", "bz2", "lz4", "tf"));

void ExpectOnPath(const LaserScan& s, double t) {
  // The fixture's robot: x = t, heading 0.1 t; odometry at 0.1 s steps, linear between.
  EXPECT_NEAR(s.odometry.x(), t, 1e-8) << t;
  EXPECT_NEAR(s.odometry.y(), 0.0, 1e-12) << t;
  EXPECT_NEAR(s.odometry.theta(), 0.1 * t, 1e-8) << t;
  EXPECT_NEAR(s.sensor_offset.x(), 0.3, 1e-12);
  EXPECT_NEAR(s.sensor_offset.y(), -0.1, 1e-12);
  EXPECT_NEAR(std::abs(s.sensor_offset.theta()), std::numbers::pi, 1e-12);
}

TEST(Ros1Bag, InterpolatesOdometryToEachScanAndAppliesTheExtrinsic) {
  const fs::path bag = CaseBag("odom");
  LogReader reader(bag.string());
  EXPECT_EQ(reader.description(), "scan topic /scan, odometry /odom (odom -> base_link)");
  const std::vector<LaserScan> scans = Scans(reader);
  ASSERT_EQ(scans.size(), 20u);
  // The scan at -0.05 s precedes the first odometry: skipped, with a warning naming it.
  EXPECT_EQ(reader.skippedScans(), 1u);
  ASSERT_EQ(reader.warnings().size(), 1u);
  EXPECT_NE(reader.warnings()[0].find(bag.string() + ": /scan scan at 99.950000 s: no odometry"),
            std::string::npos)
      << reader.warnings()[0];
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const LaserScan& s = scans[k];
    const double t = 0.05 + 0.1 * static_cast<double>(k);
    EXPECT_NEAR(s.timestamp, 100.0 + t, 1e-6);
    ExpectOnPath(s, t);
    EXPECT_DOUBLE_EQ(s.angle_min, -0.5);
    EXPECT_DOUBLE_EQ(s.angle_increment, 0.25);
    EXPECT_EQ(s.max_range, 20.0);
    ASSERT_EQ(s.ranges.size(), 5u);
    EXPECT_EQ(s.ranges[0], 1.0f);
    EXPECT_TRUE(std::isnan(s.ranges[1]));
    EXPECT_TRUE(std::isinf(s.ranges[2]));
    EXPECT_TRUE(std::isnan(s.ranges[3])) << "below range_min is no reading";
    EXPECT_EQ(s.ranges[4], 2.0f);
    // NaN, inf and below-minimum readings give no points: two of five beams are points.
    EXPECT_EQ(slam2d::ScanToPoints(s).size(), 2u);
  }
}

TEST(Ros1Bag, OdometryFromTheLowestMovingTfEdgeAboveTheLaser) {
  const fs::path bag = CaseBag("tf");
  LogReader reader(bag.string());
  // map -> odom moves too; odom -> base_footprint is the lowest moving edge.
  EXPECT_EQ(reader.description(), "scan topic /scan, odometry from tf (odom -> base_footprint)");
  const std::vector<LaserScan> scans = Scans(reader);
  ASSERT_EQ(scans.size(), 20u);
  for (std::size_t k = 0; k < scans.size(); ++k)
    ExpectOnPath(scans[k], 0.05 + 0.1 * static_cast<double>(k));
  // Frames named by hand: the same edge.
  LogReader named(bag.string(), {.carmen = {}, .bag = {"", "", "odom", "base_footprint"}});
  EXPECT_EQ(Scans(named).size(), 20u);
}

TEST(Ros1Bag, SeveralScanTopicsNeedAChoice) {
  const fs::path bag = CaseBag("two_scans");
  const std::string e = ErrorOf(bag);
  EXPECT_NE(e.find(bag.string() + ": several sensor_msgs/LaserScan topics (/scan, /scan2)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("--scan-topic"), std::string::npos) << e;
  LogReader reader(bag.string(), {.carmen = {}, .bag = Topics("/scan2")});
  EXPECT_EQ(Scans(reader).size(), 20u);
  EXPECT_EQ(reader.description(), "scan topic /scan2, odometry /odom (odom -> base_link)");
}

TEST(Ros1Bag, NamedTopicOfTheWrongTypeOrAbsentIsAnError) {
  const fs::path bag = CaseBag("two_scans");
  EXPECT_NE(ErrorOf(bag, Topics("/odom"))
                .find("topic /odom holds nav_msgs/Odometry, not sensor_msgs/LaserScan"),
            std::string::npos);
  EXPECT_NE(ErrorOf(bag, Topics("/laser"))
                .find("no topic /laser (sensor_msgs/LaserScan topics: /scan, /scan2)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(bag, Topics("/scan", "/scan2"))
                .find("holds sensor_msgs/LaserScan, not nav_msgs/Odometry"),
            std::string::npos);
}

TEST(Ros1Bag, TfLoopIsAnError) {
  const fs::path bag = CaseBag("tf_loop");
  const std::string e = ErrorOf(bag);
  EXPECT_NE(e.find(bag.string() +
                   ": tf loop: laser -> base_link -> base_footprint -> odom -> base_footprint"),
            std::string::npos)
      << e;
}

TEST(Ros1Bag, ScansWhoseRangesDoNotMatchTheirAnglesAreSkipped) {
  const fs::path bag = CaseBag("bad_size");
  LogReader reader(bag.string());
  EXPECT_EQ(Scans(reader).size(), 10u);
  EXPECT_EQ(reader.skippedScans(), 10u);
  ASSERT_FALSE(reader.warnings().empty());
  EXPECT_NE(reader.warnings()[0].find("3 ranges for 5 angles"), std::string::npos)
      << reader.warnings()[0];
}

TEST(Ros1Bag, WithoutOdometryTheScansComeWithoutIt) {
  const fs::path bag = CaseBag("no_odom");
  LogReader reader(bag.string());
  const std::vector<LaserScan> scans = Scans(reader);
  ASSERT_EQ(scans.size(), 20u);
  for (const LaserScan& s : scans) {
    EXPECT_FALSE(s.has_odometry);
    EXPECT_TRUE(s.odometry.isApprox(slam2d::Pose2(), 0.0));
    // Placed on the root of the laser's static chain: base_link, with the laser's extrinsic.
    EXPECT_NEAR(s.sensor_offset.x(), 0.3, 1e-12);
    EXPECT_NEAR(s.sensor_offset.y(), -0.1, 1e-12);
    EXPECT_NEAR(std::abs(s.sensor_offset.theta()), std::numbers::pi, 1e-6);
  }
  EXPECT_EQ(reader.description(), "scan topic /scan, no odometry (base base_link)");
  // Frames the user named that do not move are still an error.
  const std::string e = ErrorOf(bag, {"", "", "odom", ""});
  EXPECT_NE(e.find(bag.string() + ": no odometry for the scans on /scan"), std::string::npos) << e;
}

TEST(Ros1Bag, TruncatedOrCorruptBagIsAnErrorNamingTheFile) {
  const std::string log = slam2d::testing::SourcePath("data/office/log.clf.gz").string();
  const fs::path dir = BagTempDir("truncated");
  const fs::path bag = dir / "office.bag";
  SLAM2D_WRITE_FIXTURE("carmen_to_ros1_bag.py " + log + " " + bag.string() +
                       " --max-scans 200 --compression lz4");
  std::string bytes;
  {
    std::ifstream in(bag, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (const std::size_t size :
       {std::size_t{20}, std::size_t{3000}, bytes.size() / 2, bytes.size() - 10}) {
    const fs::path cut = dir / ("cut" + std::to_string(size) + ".bag");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(size));
    const std::string e = ErrorOf(cut);
    EXPECT_NE(e.find(cut.string() + ": byte offset "), std::string::npos) << size << ": " << e;
  }
  // Garbage over a chunk's compressed data: an error, not a crash.
  std::string corrupt = bytes;
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 2000; ++i)
    corrupt[i] = static_cast<char>(i * 37);
  const fs::path bad = dir / "corrupt.bag";
  std::ofstream(bad, std::ios::binary)
      .write(corrupt.data(), static_cast<std::streamsize>(corrupt.size()));
  EXPECT_NE(ErrorOf(bad).find(bad.string() + ": "), std::string::npos);
}

}  // namespace
