// SPDX-License-Identifier: MIT
// Write -> read -> equal for g2o, TORO, TUM, relations; CARMEN line formatting round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "slam2d/core/carmen.h"
#include "slam2d/core/graph_io.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"

namespace slam2d {
namespace {

std::filesystem::path TempDir() {
  auto dir = std::filesystem::temp_directory_path() /
             ("slam2d_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

PoseGraph RandomGraph(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  PoseGraph g;
  for (int i = 0; i < n; ++i) g.AddNode(NodeId(i * 3 + 7), Pose2(u(rng), u(rng), u(rng)));
  for (int i = 0; i + 1 < n; ++i) {
    Edge e;
    e.from = NodeId(i * 3 + 7);
    e.to = NodeId((i + 1) * 3 + 7);
    e.measurement = Pose2(u(rng), u(rng), u(rng));
    Eigen::Matrix3d a = Eigen::Matrix3d::Random();
    e.information = a * a.transpose() + Eigen::Matrix3d::Identity();
    g.AddEdge(e);
  }
  g.SetFixed(NodeId(7));
  return g;
}

void ExpectGraphsEqual(const PoseGraph& a, const PoseGraph& b, double tol) {
  ASSERT_EQ(a.numNodes(), b.numNodes());
  ASSERT_EQ(a.numEdges(), b.numEdges());
  for (std::size_t i = 0; i < a.numNodes(); ++i) {
    EXPECT_EQ(a.nodes()[i].id, b.nodes()[i].id);
    EXPECT_TRUE(a.nodes()[i].pose.isApprox(b.nodes()[i].pose, tol)) << a.nodes()[i].pose;
  }
  for (std::size_t i = 0; i < a.numEdges(); ++i) {
    const Edge &ea = a.edges()[i], &eb = b.edges()[i];
    EXPECT_EQ(ea.from, eb.from);
    EXPECT_EQ(ea.to, eb.to);
    EXPECT_TRUE(ea.measurement.isApprox(eb.measurement, tol));
    EXPECT_TRUE(ea.information.isApprox(eb.information, tol)) << ea.information << "\n" << eb.information;
  }
}

TEST(GraphIo, G2oRoundTrip) {
  std::mt19937 rng(1);
  const PoseGraph g = RandomGraph(50, rng);
  const auto path = (TempDir() / "g.g2o").string();
  WriteG2o(path, g);
  const GraphReadResult r = ReadGraph(path);
  EXPECT_EQ(r.format, GraphFormat::kG2o);
  EXPECT_TRUE(r.has_vertices);
  ExpectGraphsEqual(g, r.graph, 1e-12);
  ASSERT_EQ(r.graph.fixed().size(), 1u);
  EXPECT_EQ(r.graph.fixed()[0], NodeId(7));
}

TEST(GraphIo, ToroRoundTripKeepsInformationOrder) {
  std::mt19937 rng(2);
  const PoseGraph g = RandomGraph(50, rng);
  const auto path = (TempDir() / "g.graph").string();
  WriteToro(path, g);
  const GraphReadResult r = ReadGraph(path);
  EXPECT_EQ(r.format, GraphFormat::kToro);
  ExpectGraphsEqual(g, r.graph, 1e-12);
}

TEST(GraphIo, ToroInformationOrderIsXxXyYyTtXtYt) {
  const auto path = (TempDir() / "order.graph").string();
  {
    std::ofstream out(path);
    out << "VERTEX2 0 0 0 0\nVERTEX2 1 1 0 0\nEDGE2 0 1 1 0 0 10 1 20 30 2 3\n";
  }
  const Eigen::Matrix3d I = ReadGraph(path).graph.edges()[0].information;
  EXPECT_DOUBLE_EQ(I(0, 0), 10);
  EXPECT_DOUBLE_EQ(I(0, 1), 1);
  EXPECT_DOUBLE_EQ(I(1, 1), 20);
  EXPECT_DOUBLE_EQ(I(2, 2), 30);
  EXPECT_DOUBLE_EQ(I(0, 2), 2);
  EXPECT_DOUBLE_EQ(I(1, 2), 3);
  EXPECT_DOUBLE_EQ(I(2, 1), 3);
}

TEST(GraphIo, EdgesOnlyFileCreatesVertices) {
  const auto path = (TempDir() / "edges.g2o").string();
  {
    std::ofstream out(path);
    out << "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n\n";
  }
  const GraphReadResult r = ReadGraph(path);
  EXPECT_FALSE(r.has_vertices);
  EXPECT_EQ(r.graph.numNodes(), 3u);
  EXPECT_EQ(r.graph.numEdges(), 2u);
  EXPECT_EQ(r.graph.edges()[0].kind, EdgeKind::kOdometry);
}

TEST(GraphIo, IsamSquareRootInformation) {
  const auto path = (TempDir() / "isam.txt").string();
  {
    std::ofstream out(path);
    out << "ODOMETRY 0 1 1 0 0 2 0 0 3 0 4\n";
  }
  const GraphReadResult r = ReadGraph(path);
  EXPECT_EQ(r.format, GraphFormat::kIsam);
  const Eigen::Matrix3d I = r.graph.edges()[0].information;
  EXPECT_DOUBLE_EQ(I(0, 0), 4);
  EXPECT_DOUBLE_EQ(I(1, 1), 9);
  EXPECT_DOUBLE_EQ(I(2, 2), 16);
}

TEST(TumIo, RoundTrip) {
  Trajectory t;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 100; ++i) t.push_back({976052905.167303 + 0.1 * i, Pose2(u(rng), u(rng), u(rng))});
  const auto path = (TempDir() / "t.tum").string();
  WriteTum(path, t);
  const Trajectory back = ReadTum(path);
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_NEAR(back[i].timestamp, t[i].timestamp, 1e-6);
    EXPECT_TRUE(back[i].pose.isApprox(t[i].pose, 1e-7)) << back[i].pose << " vs " << t[i].pose;
  }
}

TEST(TumIo, PoseAtInterpolatesAndRejectsOutside) {
  const Trajectory t = {{0.0, Pose2(0, 0, 0)}, {1.0, Pose2(2, 0, 1.0)}, {2.0, Pose2(2, 2, 1.0)}};
  EXPECT_TRUE(PoseAt(t, 0.5)->isApprox(Pose2(1, 0, 0.5)));
  EXPECT_TRUE(PoseAt(t, 2.0)->isApprox(Pose2(2, 2, 1.0)));
  EXPECT_FALSE(PoseAt(t, -0.1).has_value());
  EXPECT_FALSE(PoseAt(t, 2.1).has_value());
  EXPECT_FALSE(PoseAt(t, 0.5, 0.5).has_value());  // gap of 1 s exceeds 0.5 s
}

TEST(RelationsIo, RoundTrip) {
  const std::vector<Relation> rel = {{1.5, 2.5, Pose2(0.1, -0.2, 0.3)}, {3.0, 4.25, Pose2(-1, 2, -3)}};
  const auto path = (TempDir() / "r.relations").string();
  WriteRelations(path, rel);
  const auto back = ReadRelations(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(back[i].t1, rel[i].t1);
    EXPECT_DOUBLE_EQ(back[i].t2, rel[i].t2);
    EXPECT_TRUE(back[i].T_1_2.isApprox(rel[i].T_1_2, 1e-9));
  }
}

TEST(CarmenIo, FormattedLinesReadBack) {
  LaserScan scan;
  scan.timestamp = 100.25;
  scan.logger_timestamp = 0.5;
  scan.ranges = {1.0f, 2.5f, 30.0f, 4.125f};
  scan.pose = Pose2(1, 2, 0.5);
  scan.odometry = Pose2(1.1, 2.1, 0.6);
  OdometryRecord odom;
  odom.timestamp = 100.2;
  odom.pose = Pose2(3, 4, -1);
  odom.tv = 0.5;
  const auto path = (TempDir() / "log.clf").string();
  {
    std::ofstream out(path);
    out << "# comment\nPARAM robot_frontlaser_offset 0.25 nohost 0\n" << FormatOdom(odom) << "\n"
        << FormatFlaser(scan) << "\n";
  }
  CarmenReadOptions options;
  options.flaser_max_range = 30.0;
  CarmenReader reader(path, options);
  auto p = reader.Next();
  ASSERT_TRUE(p && std::holds_alternative<ParamRecord>(*p));
  auto o = reader.Next();
  ASSERT_TRUE(o && std::holds_alternative<OdometryRecord>(*o));
  EXPECT_TRUE(std::get<OdometryRecord>(*o).pose.isApprox(odom.pose, 1e-6));
  EXPECT_DOUBLE_EQ(std::get<OdometryRecord>(*o).tv, 0.5);
  auto s = reader.Next();
  ASSERT_TRUE(s && std::holds_alternative<LaserScan>(*s));
  const LaserScan& back = std::get<LaserScan>(*s);
  ASSERT_EQ(back.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(back.ranges[3], 4.125f);
  EXPECT_DOUBLE_EQ(back.timestamp, 100.25);
  EXPECT_TRUE(back.pose.isApprox(scan.pose, 1e-6));
  EXPECT_TRUE(back.odometry.isApprox(scan.odometry, 1e-6));
  EXPECT_TRUE(back.sensor_offset.isApprox(Pose2(0.25, 0, 0)));
  // Max-range readings are dropped as "no return".
  EXPECT_EQ(ScanToPoints(back).size(), 3u);
  EXPECT_FALSE(reader.Next().has_value());
  EXPECT_EQ(reader.skippedLines(), 1u);
}

TEST(LaserScan, PointsInRobotFrameDropInvalid) {
  LaserScan scan;
  scan.angle_min = -1.5707963267948966;
  scan.angle_increment = 1.5707963267948966;
  scan.max_range = 10.0;
  scan.sensor_offset = Pose2(0.5, 0.0, 0.0);
  scan.ranges = {1.0f, std::numeric_limits<float>::quiet_NaN(), 2.0f, 10.0f, -1.0f};
  const auto pts = ScanToPoints(scan);
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_TRUE(pts[0].isApprox(Eigen::Vector2d(0.5, -1.0), 1e-12));
  EXPECT_TRUE(pts[1].isApprox(Eigen::Vector2d(0.5, 2.0), 1e-12));
}

}  // namespace
}  // namespace slam2d
