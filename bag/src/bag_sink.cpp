// SPDX-License-Identifier: MIT
// A log's scans as ROS messages, laid out as the test fixtures' independent writers lay them
// out: /tf_static base_link -> laser once, then per scan /odom and /tf (odom -> base_link) and
// /scan, all stamped with the scan's time. Record times never step back (as a recorder's).
#include <charconv>
#include <cmath>
#include <limits>

#include "log_sink.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {

RosTime StampFromSeconds(double t, const std::string& name) {
  if (!std::isfinite(t) || t < 0.0 || t >= 4294967296.0) {
    throw Error(name + ": timestamp " + std::to_string(t) +
                " s is outside what a ROS time holds (0 to 2^32 s)");
  }
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed);
  std::string s(buf, r.ptr);
  std::size_t dot = s.find('.');
  if (dot != std::string::npos && s.size() - dot - 1 > 9) {
    r = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::fixed, 9);
    s.assign(buf, r.ptr);
    dot = s.find('.');
  }
  RosTime out;
  out.sec = std::stoll(s.substr(0, dot));
  if (dot != std::string::npos) {
    out.nsec =
        static_cast<std::uint32_t>(std::stoul((s.substr(dot + 1) + "000000000").substr(0, 9)));
  }
  return out;
}

namespace {

double Step(double v, int k) {
  for (int i = 0; i < std::abs(k); ++i)
    v = std::nextafter(v, k > 0 ? std::numeric_limits<double>::infinity()
                                : -std::numeric_limits<double>::infinity());
  return v;
}

}  // namespace

Transform3 PlanarTransform(double x, double y, double theta) {
  Transform3 t;
  t.x = x;
  t.y = y;
  const double z0 = std::sin(theta / 2.0), w0 = std::cos(theta / 2.0);
  t.qz = z0;
  t.qw = w0;
  // 0, 1, -1, 2, -2, ...: the smallest nudge first.
  for (int i = 0; i <= 32; ++i) {
    const int dz = (i + 1) / 2 * (i % 2 == 1 ? 1 : -1);
    for (int j = 0; j <= 128; ++j) {
      const int dw = (j + 1) / 2 * (j % 2 == 1 ? 1 : -1);
      const double z = Step(z0, dz), w = Step(w0, dw);
      if (2.0 * std::atan2(z, w) == theta) {
        t.qz = z;
        t.qw = w;
        return t;
      }
    }
  }
  return t;
}

namespace {

bool Before(RosTime a, RosTime b) { return a.sec < b.sec || (a.sec == b.sec && a.nsec < b.nsec); }

class BagSink final : public RecordSink {
 public:
  BagSink(std::unique_ptr<BagWriter> writer, const std::string& name, BagCounts* counts)
      : writer_(std::move(writer)), name_(name), counts_(counts) {}

  bool Scan(const LaserScan& s) override {
    const RosTime stamp = StampFromSeconds(s.timestamp, name_);
    if (!started_) {
      record_ = stamp;
      sensor_ = s.sensor;
      if (counts_) counts_->first = stamp;
      const Pose2& o = s.sensor_offset;
      writer_->WriteTf(
          {{stamp, "base_link", "laser", PlanarTransform(o.x(), o.y(), o.theta()), true}}, true,
          record_);
      Count(kTfStaticTopic);
      started_ = true;
    } else if (s.sensor != sensor_) {
      return false;
    }
    if (Before(record_, stamp)) record_ = stamp;
    // A scan without odometry gets none: a bag without it is read back so.
    if (s.has_odometry) {
      const Transform3 odom =
          PlanarTransform(s.odometry.x(), s.odometry.y(), s.odometry.theta());
      writer_->WriteOdometry({stamp, "odom", "base_link", odom}, record_);
      writer_->WriteTf({{stamp, "odom", "base_link", odom, false}}, false, record_);
      Count(kOdomTopic);
      Count(kTfTopic);
    }
    writer_->WriteScan(Message(s, stamp), record_);
    Count(kScanTopic);
    if (counts_) counts_->last = record_;
    return true;
  }
  bool Odometry(const OdometryRecord&) override { return false; }
  bool Param(const ParamRecord&) override { return false; }
  void Close() override { writer_->Close(); }

 private:
  static ScanMessage Message(const LaserScan& s, RosTime stamp) {
    ScanMessage m;
    m.stamp = stamp;
    m.frame_id = "laser";
    m.angle_min = static_cast<float>(s.angle_min);
    m.angle_increment = static_cast<float>(s.angle_increment);
    const double last = s.ranges.empty() ? 0.0 : static_cast<double>(s.ranges.size() - 1);
    m.angle_max = static_cast<float>(s.angle_min + last * s.angle_increment);
    m.range_min = 0.0f;
    // An unknown "no return" range: every finite reading is a return.
    m.range_max = s.max_range > 0.0 ? static_cast<float>(s.max_range)
                                    : std::numeric_limits<float>::infinity();
    m.ranges = s.ranges;
    return m;
  }
  void Count(const char* topic) {
    if (counts_) ++counts_->messages[topic];
  }

  std::unique_ptr<BagWriter> writer_;
  std::string name_;
  BagCounts* counts_;
  bool started_ = false;
  std::string sensor_;
  RosTime record_;
};

}  // namespace

std::unique_ptr<RecordSink> MakeBagSink(std::unique_ptr<BagWriter> writer, const std::string& name,
                                        BagCounts* counts) {
  return std::make_unique<BagSink>(std::move(writer), name, counts);
}

}  // namespace slam2d::bag
