// SPDX-License-Identifier: MIT
// The converter's encodings: stamps (the text's digits), headings (exact under 2 atan2(z, w)),
// the CDR writer (the byte layout XCDR1 prescribes, read back by the decoder) and the MCAP
// writer (read back by the MCAP reader, several chunks, each compression).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "bag_fixtures.h"
#include "cdr.h"
#include "cdr_writer.h"
#include "log_sink.h"
#include "mcap_reader.h"
#include "mcap_writer.h"
#include "slam2d/core/error.h"
#include "tf_tree.h"

namespace {

namespace fs = std::filesystem;
using namespace slam2d::bag;

TEST(ConvertStamps, AMicrosecondTimestampKeepsItsDigitsAndReadsBackExactly) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<long long> secs(0, 4000000000LL);
  std::uniform_int_distribution<int> usecs(0, 999999);
  for (int i = 0; i < 20000; ++i) {
    const long long s = secs(rng);
    const int us = usecs(rng);
    char text[64];
    std::snprintf(text, sizeof text, "%lld.%06d", s, us);
    const double t = std::strtod(text, nullptr);
    const RosTime r = StampFromSeconds(t, "x");
    ASSERT_EQ(r.sec, s) << text;
    ASSERT_EQ(r.nsec, static_cast<std::uint32_t>(us) * 1000u) << text;
    ASSERT_EQ(ToSeconds(r), t) << text;
  }
  const RosTime n = StampFromSeconds(1.123456789, "x");
  EXPECT_EQ(n.sec, 1);
  EXPECT_EQ(n.nsec, 123456789u);
  EXPECT_THROW(StampFromSeconds(-1.0, "x"), slam2d::Error);
  EXPECT_THROW(StampFromSeconds(std::nan(""), "x"), slam2d::Error);
}

TEST(ConvertHeadings, TheQuaternionsYawIsTheHeadingExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 20000; ++i) {
    // Headings as a log prints them (6 decimals) and arbitrary doubles.
    double theta = angle(rng);
    if (i % 2 == 0) theta = std::round(theta * 1e6) / 1e6;
    const Transform3 t = PlanarTransform(1.5, -2.25, theta);
    ASSERT_EQ(2.0 * std::atan2(t.qz, t.qw), theta) << theta;
    ASSERT_NEAR(t.qz * t.qz + t.qw * t.qw, 1.0, 1e-14);
    ASSERT_EQ(ToPose2(t).theta(), theta);
    ASSERT_EQ(ToPose2(t).x(), 1.5);
  }
  EXPECT_EQ(ToPose2(PlanarTransform(0, 0, std::numbers::pi)).theta(), std::numbers::pi);
}

const std::string kFile = "t.mcap", kTopic = "/scan";

TEST(ConvertCdr, ALaserScanHasXcdr1sLayoutAndDecodesBack) {
  ScanMessage s;
  s.stamp = {100, 250000000};
  s.frame_id = "laser";
  s.angle_min = -1.5f;
  s.angle_max = 1.5f;
  s.angle_increment = 0.75f;
  s.range_max = 30.0f;
  s.ranges = {1.0f, 2.5f, 3.25f, 4.0f, 5.0f};
  const std::string b = EncodeLaserScan(s);
  // Encapsulation (4), stamp (8), frame_id length and "laser\0" (10), 2 bytes of padding to
  // align the 7 float32 (28), ranges count and 5 floats (24), intensities count (4).
  ASSERT_EQ(b.size(), 4u + 8 + 10 + 2 + 28 + 24 + 4);
  EXPECT_EQ(b.substr(0, 4), std::string("\0\1\0\0", 4));
  EXPECT_EQ(b.substr(16, 6), std::string("laser\0", 6));
  const ScanMessage d = DecodeLaserScan(b, {kFile, 0, kTopic});
  EXPECT_EQ(d.stamp.sec, 100);
  EXPECT_EQ(d.stamp.nsec, 250000000u);
  EXPECT_EQ(d.frame_id, "laser");
  EXPECT_EQ(d.angle_min, -1.5f);
  EXPECT_EQ(d.angle_max, 1.5f);
  EXPECT_EQ(d.angle_increment, 0.75f);
  EXPECT_EQ(d.range_max, 30.0f);
  EXPECT_EQ(d.ranges, s.ranges);
}

TEST(ConvertCdr, OdometryAndTfDecodeBack) {
  const Transform3 pose{1.25, -3.5, 0.0, 0.0, 0.0, std::sin(0.3), std::cos(0.3)};
  // Header (8 + 4 + "odom\0" = 17, padded to 20), child (4 + 10 = 34, padded to 40), then 7 +
  // 36 + 6 + 36 float64.
  const std::string ob = EncodeOdometry({{7, 5}, "odom", "base_link", pose});
  ASSERT_EQ(ob.size(), 4u + 40 + 8 * (7 + 36 + 6 + 36));
  const OdometryMessage o = DecodeOdometry(ob, {kFile, 0, kTopic});
  EXPECT_EQ(o.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.stamp.nsec, 5u);
  EXPECT_EQ(o.pose.x, 1.25);
  EXPECT_EQ(o.pose.qz, std::sin(0.3));
  std::vector<TransformMessage> in = {{{1, 2}, "odom", "base_link", pose, false},
                                      {{3, 4}, "base_link", "laser", Transform3{}, false}};
  std::vector<TransformMessage> out;
  DecodeTfMessage(EncodeTfMessage(in), {kFile, 0, kTopic}, true, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].parent, "base_link");
  EXPECT_EQ(out[1].child, "laser");
  EXPECT_EQ(out[1].stamp.sec, 3);
  EXPECT_EQ(out[0].transform.qw, std::cos(0.3));
  EXPECT_TRUE(out[0].is_static);
}

TEST(ConvertMcap, TheMcapReaderReadsBackEveryRecordAcrossChunks) {
  const fs::path dir = slam2d::testing::BagTempDir("convert_mcap_writer");
  for (const char* compression : {"", "lz4", "zstd"}) {
    const fs::path file = dir / (std::string("w") + compression + ".mcap");
    {
      std::ofstream out(file, std::ios::binary);
      McapWriter w(out, compression, "ros2", 4096);  // a chunk every ~40 messages
      const std::uint16_t schema = w.AddSchema("pkg/msg/T", "ros2msg", "int32 a");
      const std::uint16_t a = w.AddChannel("/a", schema, "cdr");
      const std::uint16_t b = w.AddChannel("/b", schema, "cdr");
      for (int i = 0; i < 500; ++i) {
        w.AddMessage(i % 3 == 0 ? b : a, 1000u + static_cast<unsigned>(i), 7,
                     std::string(80, static_cast<char>('a' + i % 26)));
      }
      w.Finish();
    }
    McapReader r(file.string());
    McapRecord rec;
    int messages = 0, schemas = 0, channels = 0;
    while (r.Next(rec)) {
      if (rec.kind == McapRecord::Kind::kSchema) {
        ++schemas;
        EXPECT_EQ(rec.name, "pkg/msg/T");
        EXPECT_EQ(rec.data, "int32 a");
      } else if (rec.kind == McapRecord::Kind::kChannel) {
        EXPECT_EQ(rec.name, channels == 0 ? "/a" : "/b");
        ++channels;
      } else {
        ASSERT_EQ(rec.log_time, 1000u + static_cast<unsigned>(messages)) << compression;
        ASSERT_EQ(rec.id, messages % 3 == 0 ? 1 : 0);
        ASSERT_EQ(rec.data, std::string(80, static_cast<char>('a' + messages % 26)));
        ++messages;
      }
    }
    EXPECT_EQ(schemas, 1);
    EXPECT_EQ(channels, 2);
    EXPECT_EQ(messages, 500) << compression;
  }
}

}  // namespace
