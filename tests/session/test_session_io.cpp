// SPDX-License-Identifier: MIT
// The session file: every field back exactly, and every kind of damage a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

#include "slam2d/core/error.h"
#include "slam2d/session/session_io.h"

namespace slam2d {
namespace {

/// A session with random values in every field (NaN ranges, as real views have).
Session RandomSession(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  Session s;
  s.laser = {181, -1.5707963267948966, 0.017453292519943295, 30.0};
  s.config_yaml = "preprocess:\n  # m\n  max_range: 30\n";
  for (int k = 0; k < 7; ++k) {
    SessionKeyframe f;
    f.id = NodeId(k);
    f.scan_index = static_cast<std::size_t>(10 * k + 3);
    f.timestamp = 1e8 + 0.1 * k;
    f.pose = Pose2(u(rng), u(rng), u(rng) / 20.0);
    f.path_distance = 0.37 * k;
    for (int i = 0; i < 9; ++i) f.edge_cov(i / 3, i % 3) = u(rng);
    for (int i = 0; i < 20 + k; ++i) f.points.emplace_back(u(rng), u(rng));
    for (int i = 0; i < k % 3; ++i) f.moved_points.emplace_back(u(rng), u(rng));
    f.view.T_robot_sensor = Pose2(0.1, -0.02, 0.01);
    f.view.angle_min = -1.57;
    f.view.angle_increment = 0.0174;
    for (int i = 0; i < 181; ++i) {
      f.view.ranges.push_back(i % 11 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                          : static_cast<float>(std::abs(u(rng))));
    }
    s.keyframes.push_back(std::move(f));
  }
  for (int k = 1; k < 7; ++k) {
    Edge e;
    e.from = NodeId(k - 1);
    e.to = NodeId(k);
    e.measurement = Pose2(u(rng), u(rng), u(rng) / 20.0);
    for (int i = 0; i < 9; ++i) e.information(i / 3, i % 3) = u(rng);
    e.kind = k % 3 == 0 ? EdgeKind::kLoopClosure : EdgeKind::kScanMatch;
    s.edges.push_back(e);
  }
  s.fixed = {NodeId(0)};
  return s;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool SamePose(const Pose2& a, const Pose2& b) {
  return SameBits(a.x(), b.x()) && SameBits(a.y(), b.y()) && SameBits(a.theta(), b.theta());
}

void ExpectSame(const Session& a, const Session& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.laser, b.laser);
  EXPECT_EQ(a.config_yaml, b.config_yaml);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const SessionKeyframe &x = a.keyframes[k], &y = b.keyframes[k];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.scan_index, y.scan_index);
    EXPECT_TRUE(SameBits(x.timestamp, y.timestamp));
    EXPECT_TRUE(SamePose(x.pose, y.pose)) << k;
    EXPECT_TRUE(SameBits(x.path_distance, y.path_distance));
    EXPECT_TRUE(x.edge_cov == y.edge_cov);
    EXPECT_EQ(x.points, y.points);
    EXPECT_EQ(x.moved_points, y.moved_points);
    EXPECT_TRUE(SamePose(x.view.T_robot_sensor, y.view.T_robot_sensor));
    EXPECT_TRUE(SameBits(x.view.angle_min, y.view.angle_min));
    EXPECT_TRUE(SameBits(x.view.angle_increment, y.view.angle_increment));
    ASSERT_EQ(x.view.ranges.size(), y.view.ranges.size());
    for (std::size_t i = 0; i < x.view.ranges.size(); ++i) {
      EXPECT_TRUE(SameBits(x.view.ranges[i], y.view.ranges[i])) << k << " " << i;
    }
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    EXPECT_EQ(a.edges[e].from, b.edges[e].from);
    EXPECT_EQ(a.edges[e].to, b.edges[e].to);
    EXPECT_TRUE(SamePose(a.edges[e].measurement, b.edges[e].measurement));
    EXPECT_TRUE(a.edges[e].information == b.edges[e].information);
    EXPECT_EQ(a.edges[e].kind, b.edges[e].kind);
  }
  EXPECT_EQ(a.fixed, b.fixed);
}

std::string ErrorOf(const std::string& bytes) {
  try {
    ParseSession(bytes, "s.slam2d");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(SessionIo, RoundTripKeepsEveryFieldExactly) {
  const Session s = RandomSession(1);
  const auto path = std::filesystem::temp_directory_path() / "slam2d_session_roundtrip.slam2d";
  WriteSession(path.string(), s);
  ExpectSame(s, ReadSession(path.string()));
  std::filesystem::remove(path);
}

TEST(SessionIo, TheStreamedFileIsTheSerialisedBytes) {
  // WriteSession measures each section, then streams it with its checksum; SerializeSession
  // builds the file in memory. Sessions large enough to cross the stream's buffer many times.
  for (std::uint32_t seed : {2u, 3u}) {
    Session s = RandomSession(seed);
    for (int copy = 0; copy < 60; ++copy) {
      s.keyframes.insert(s.keyframes.end(), s.keyframes.begin(), s.keyframes.begin() + 5);
    }
    const auto path = std::filesystem::temp_directory_path() /
                      ("slam2d_session_stream_" + std::to_string(seed) + ".slam2d");
    WriteSession(path.string(), s);
    std::ifstream in(path, std::ios::binary);
    const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_GT(written.size(), 3u * (1u << 16));
    EXPECT_TRUE(written == SerializeSession(s)) << seed;
    std::filesystem::remove(path);
  }
}

TEST(SessionIo, EveryTruncationIsAnErrorNamingItsOffset) {
  const std::string bytes = SerializeSession(RandomSession(2));
  for (std::size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 97)) {
    const std::string e = ErrorOf(bytes.substr(0, n));
    ASSERT_FALSE(e.empty()) << "truncated to " << n << " bytes was read";
    EXPECT_NE(e.find("s.slam2d:0: byte "), std::string::npos) << e;
  }
}

TEST(SessionIo, ADamagedByteIsAChecksumErrorInItsSection) {
  const Session s = RandomSession(3);
  std::string bytes = SerializeSession(s);
  // The KEYF section follows LASR (28 bytes + 16) and CONF: damage a byte inside KEYF.
  const std::size_t keyf = 20 + 16 + 28 + 16 + s.config_yaml.size();
  ASSERT_EQ(bytes.substr(keyf, 4), "KEYF");
  bytes[keyf + 40] = static_cast<char>(bytes[keyf + 40] ^ 0x10);
  const std::string e = ErrorOf(bytes);
  EXPECT_NE(e.find("byte " + std::to_string(keyf)), std::string::npos) << e;
  EXPECT_NE(e.find("section KEYF: checksum mismatch"), std::string::npos) << e;
}

TEST(SessionIo, BadMagicAndNewerVersionAreClearErrors) {
  std::string bytes = SerializeSession(RandomSession(4));
  std::string not_session = bytes;
  not_session[0] = 'X';
  EXPECT_NE(ErrorOf(not_session).find("not a slam2d session file"), std::string::npos);
  Session newer = RandomSession(4);
  newer.version = kSessionFormatVersion + 1;
  const std::string e = ErrorOf(SerializeSession(newer));
  EXPECT_NE(e.find("format version " + std::to_string(kSessionFormatVersion + 1)),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("newer slam2d"), std::string::npos) << e;
  EXPECT_THROW(ReadSession("/nonexistent/s.slam2d"), Error);
}

TEST(SessionIo, LaserGeometryMismatchSaysWhatDiffers) {
  const LaserGeometry a{181, -1.5707963267948966, 0.017453292519943295, 30.0};
  EXPECT_EQ(GeometryMismatch(a, a), "");
  LaserGeometry b = a;
  b.max_range = 0.0;  // unknown: not compared
  EXPECT_EQ(GeometryMismatch(a, b), "");
  b.beams = 361;
  EXPECT_NE(GeometryMismatch(a, b).find("181 beams, the log's 361"), std::string::npos);
  b = a;
  b.angle_increment = 0.5 * a.angle_increment;
  EXPECT_NE(GeometryMismatch(a, b).find("deg apart"), std::string::npos);
  b = a;
  b.max_range = 80.0;
  EXPECT_NE(GeometryMismatch(a, b).find("reaches 30 m, the log's 80 m"), std::string::npos);
}

TEST(SessionIo, MapPointsAreTheKeyframesPointsInTheMapFrame) {
  const Session s = RandomSession(5);
  const PointCloud2 map = SessionMapPoints(s);
  std::size_t i = 0;
  for (const SessionKeyframe& k : s.keyframes) {
    for (const Eigen::Vector2d& p : k.points) {
      const double c = std::cos(k.pose.theta()), sn = std::sin(k.pose.theta());
      const Eigen::Vector2d expected(k.pose.x() + c * p.x() - sn * p.y(),
                                     k.pose.y() + sn * p.x() + c * p.y());
      ASSERT_LT((map[i++] - expected).norm(), 1e-12);
    }
  }
  EXPECT_EQ(i, map.size());
}

}  // namespace
}  // namespace slam2d
