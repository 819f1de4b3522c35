// SPDX-License-Identifier: MIT
// The CDR decoders on payloads laid out by hand from the XCDR1 rules (little- and big-endian):
// a misplaced alignment or a wrong field order shows as a wrong value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "cdr.h"
#include "slam2d/core/error.h"

namespace {

using slam2d::bag::CdrSource;

/// Appends values with XCDR1 alignment (each primitive at a multiple of its size, counted from
/// the byte after the 4-byte encapsulation header), in the chosen byte order.
class Payload {
 public:
  explicit Payload(bool big_endian) : big_(big_endian), bytes_(4, '\0') {
    bytes_[1] = big_endian ? 0 : 1;
  }
  template <typename T>
  Payload& Put(T v) {
    while ((bytes_.size() - 4) % sizeof(T) != 0) bytes_.push_back('\x55');  // padding, any value
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    bytes_.append(b, sizeof(T));
    return *this;
  }
  Payload& Str(const std::string& s) {
    Put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_ += s;
    bytes_.push_back('\0');
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_;
  std::string bytes_;
};

Payload Scan(bool big_endian) {
  Payload p(big_endian);
  p.Put<std::int32_t>(1700000000).Put<std::uint32_t>(250000000).Str("laser_a");  // 7 chars + NUL
  for (float v : {-1.5f, 1.5f, 0.75f, 0.001f, 0.1f, 0.05f, 25.0f}) p.Put(v);
  p.Put<std::uint32_t>(5);
  for (float v : {1.0f, 2.0f, 3.5f, INFINITY, 0.0f}) p.Put(v);
  p.Put<std::uint32_t>(0);  // no intensities
  return p;
}

TEST(Cdr, LaserScanLittleAndBigEndian) {
  const std::string file = "f.mcap", topic = "/scan";
  for (const bool big : {false, true}) {
    const Payload p = Scan(big);
    const auto s = slam2d::bag::DecodeLaserScan(p.bytes(), CdrSource{file, 0, topic});
    EXPECT_EQ(s.stamp.sec, 1700000000);
    EXPECT_EQ(s.stamp.nsec, 250000000u);
    EXPECT_EQ(s.frame_id, "laser_a");
    EXPECT_EQ(s.angle_min, -1.5f);
    EXPECT_EQ(s.angle_max, 1.5f);
    EXPECT_EQ(s.angle_increment, 0.75f);
    EXPECT_EQ(s.range_min, 0.05f);
    EXPECT_EQ(s.range_max, 25.0f);
    ASSERT_EQ(s.ranges.size(), 5u);
    EXPECT_EQ(s.ranges[2], 3.5f);
    EXPECT_TRUE(std::isinf(s.ranges[3]));
  }
}

TEST(Cdr, OdometryAndTfAlignDoublesToEight) {
  const std::string file = "f.mcap", topic = "/odom";
  Payload o(false);
  // "od" ends at byte 15 (the next length is padded to 16), "base" at 25: the doubles at 32.
  o.Put<std::int32_t>(5).Put<std::uint32_t>(7).Str("od").Str("base");
  for (double v : {1.0, 2.0, 0.5, 0.0, 0.0, 0.6, 0.8}) o.Put(v);
  const auto odom = slam2d::bag::DecodeOdometry(o.bytes(), CdrSource{file, 0, topic});
  EXPECT_EQ(odom.frame_id, "od");
  EXPECT_EQ(odom.child_frame_id, "base");
  EXPECT_EQ(odom.pose.x, 1.0);
  EXPECT_EQ(odom.pose.z, 0.5);
  EXPECT_EQ(odom.pose.qz, 0.6);
  EXPECT_EQ(odom.pose.qw, 0.8);

  Payload tf(false);
  tf.Put<std::uint32_t>(2);
  for (const char* child : {"b", "laser"}) {
    tf.Put<std::int32_t>(1).Put<std::uint32_t>(2).Str("a").Str(child);
    for (double v : {3.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0}) tf.Put(v);
  }
  std::vector<slam2d::bag::TransformMessage> out;
  slam2d::bag::DecodeTfMessage(tf.bytes(), CdrSource{file, 0, topic}, true, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].parent, "a");
  EXPECT_EQ(out[1].child, "laser");
  EXPECT_EQ(out[1].transform.y, 4.0);
  EXPECT_EQ(out[1].transform.qw, 1.0);
  EXPECT_TRUE(out[1].is_static);
}

TEST(Cdr, ShortOrForeignPayloadIsAnErrorNamingTheSource) {
  const std::string file = "bag.mcap", topic = "/scan";
  const std::string full = Scan(false).bytes();
  for (std::size_t n : {std::size_t{0}, std::size_t{3}, std::size_t{10}, full.size() - 6}) {
    try {
      slam2d::bag::DecodeLaserScan(full.substr(0, n), CdrSource{file, 1234, topic});
      ADD_FAILURE() << n << " bytes decoded";
    } catch (const slam2d::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bag.mcap: byte offset 1234: /scan message: CDR: ", 0),
                0u)
          << e.what();
    }
  }
  std::string foreign = full;
  foreign[1] = 0x0a;  // a parameter-list (mutable) encapsulation
  EXPECT_THROW(slam2d::bag::DecodeLaserScan(foreign, CdrSource{file, 0, topic}), slam2d::Error);
}

}  // namespace
