// SPDX-License-Identifier: MIT
// A CARMEN log written from any log: FLASER where the scan is what CARMEN's FLASER means (a
// 180-degree front scanner from -90 degrees, offset along x alone, as robot_frontlaser_offset
// says), else ROBOTLASER1 with its angles and laser pose; ODOM and PARAM records as they are.
#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numbers>

#include "log_sink.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

/// True when FLASER's fixed angles (CarmenReader's default rule) are the scan's.
bool HasFlaserAngles(const LaserScan& s) {
  const std::size_t n = s.ranges.size();
  if (n < 2) return false;
  const double pi = std::numbers::pi;
  const double inc = n % 2 == 1 ? pi / static_cast<double>(n - 1) : pi / static_cast<double>(n);
  return std::abs(s.angle_min + pi / 2.0) < 1e-9 && std::abs(s.angle_increment - inc) < 1e-12;
}

class CarmenSink final : public RecordSink {
 public:
  CarmenSink(const std::string& file, const std::string& name, bool gzip, const std::string& source)
      : name_(name) {
    if (gzip) {
      gz_ = gzopen(file.c_str(), "wb6");
      if (gz_ == nullptr) throw Error("cannot write " + name + ": " + std::strerror(errno));
    } else {
      out_.open(file, std::ios::binary | std::ios::trunc);
      if (!out_) throw Error("cannot write " + name + ": " + std::strerror(errno));
    }
    Line("# CARMEN log written by slam2d convert from " + source);
    Line("# message_name [message contents] ipc_timestamp ipc_hostname logger_timestamp");
  }
  ~CarmenSink() override {
    if (gz_ != nullptr) gzclose(gz_);
  }

  bool Scan(const LaserScan& scan) override {
    LaserScan s = scan;
    // CARMEN has no "no reading": a non-finite one becomes the "no return" range (or 0).
    const float none =
        s.max_range > 0.0 && std::isfinite(s.max_range) ? static_cast<float>(s.max_range) : 0.0f;
    for (float& r : s.ranges) {
      if (!std::isfinite(r)) r = none;
    }
    const Pose2& o = s.sensor_offset;
    if (!s.has_odometry) return RawLaser(s);
    if (HasFlaserAngles(s) && o.y() == 0.0 && o.theta() == 0.0 &&
        (o.x() == 0.0 || o.x() == front_offset_)) {
      Line(FormatFlaser(s));
    } else {
      Line(FormatRobotLaser(s));
    }
    return true;
  }
  bool Odometry(const OdometryRecord& odom) override {
    Line(FormatOdom(odom));
    return true;
  }
  bool Param(const ParamRecord& p) override {
    Line("PARAM " + p.name + " " + p.value + " slam2d 0.000000");
    if (p.name == "robot_frontlaser_offset") front_offset_ = std::strtod(p.value.c_str(), nullptr);
    return true;
  }
  void Close() override {
    if (gz_ != nullptr) {
      const int rc = gzclose(gz_);
      gz_ = nullptr;
      if (rc != Z_OK) throw Error("cannot write " + name_ + ": gzip write failed (disk full?)");
      return;
    }
    out_.flush();
    if (!out_) throw Error("cannot write " + name_ + ": write failed (disk full?)");
    out_.close();
  }

 private:
  /// ROBOTLASER1 laser_type start_angle fov resolution max_range accuracy remission_mode n
  /// r_1..r_n 0 laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv forward_safety
  /// side_safety turn_axis ipc_timestamp ipc_hostname logger_timestamp. Angles and the laser
  /// pose with all their digits: the reader derives the sensor offset from the two poses.
  static std::string FormatRobotLaser(const LaserScan& s) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "ROBOTLASER1 0 %.17g %.17g %.17g %.17g 0.01 0 %zu", s.angle_min,
                  s.fieldOfView(), s.angle_increment,
                  std::isfinite(s.max_range) ? s.max_range : 0.0, s.ranges.size());
    std::string out = buf;
    for (float r : s.ranges) {
      std::snprintf(buf, sizeof buf, " %.3f", static_cast<double>(r));
      out += buf;
    }
    const Pose2 laser = s.odometry * s.sensor_offset;
    std::snprintf(buf, sizeof buf, " 0 %.17g %.17g %.17g %.6f %.6f %.6f 0 0 0 0 0 %.6f slam2d %.6f",
                  laser.x(), laser.y(), laser.theta(), s.odometry.x(), s.odometry.y(),
                  s.odometry.theta(), s.timestamp, s.logger_timestamp);
    return out + buf;
  }
  /// A scan without odometry: RAWLASER1, which holds no pose (the reader marks it so); its
  /// forward laser offset said by a PARAM line before it.
  bool RawLaser(const LaserScan& s) {
    const Pose2& o = s.sensor_offset;
    if (o.y() != 0.0 || o.theta() != 0.0) {
      char where[64];
      std::snprintf(where, sizeof where, "%.6f", s.timestamp);
      throw Error("cannot write " + name_ + ": the scan at " + where +
                  " s has no odometry, and CARMEN's RAWLASER1 holds only a forward laser offset, "
                  "not this one's sideways or turned offset");
    }
    if (o.x() != front_offset_) Param({"robot_frontlaser_offset", FormatNumber(o.x())});
    char buf[256];
    std::snprintf(buf, sizeof buf, "RAWLASER1 0 %.17g %.17g %.17g %.17g 0.01 0 %zu", s.angle_min,
                  s.fieldOfView(), s.angle_increment,
                  std::isfinite(s.max_range) ? s.max_range : 0.0, s.ranges.size());
    std::string out = buf;
    for (float r : s.ranges) {
      std::snprintf(buf, sizeof buf, " %.3f", static_cast<double>(r));
      out += buf;
    }
    std::snprintf(buf, sizeof buf, " 0 %.6f slam2d %.6f", s.timestamp, s.logger_timestamp);
    Line(out + buf);
    return true;
  }
  static std::string FormatNumber(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
  }
  void Line(const std::string& line) {
    if (gz_ != nullptr) {
      const std::string l = line + "\n";
      if (gzwrite(gz_, l.data(), static_cast<unsigned>(l.size())) != static_cast<int>(l.size()))
        throw Error("cannot write " + name_ + ": gzip write failed (disk full?)");
      return;
    }
    out_ << line << '\n';
    if (!out_) throw Error("cannot write " + name_ + ": write failed (disk full?)");
  }

  std::string name_;
  gzFile gz_ = nullptr;
  std::ofstream out_;
  double front_offset_ = 0.0;
};

}  // namespace

std::unique_ptr<RecordSink> MakeCarmenSink(const std::string& file, const std::string& name,
                                           bool gzip, const std::string& source) {
  return std::make_unique<CarmenSink>(file, name, gzip, source);
}

}  // namespace slam2d::bag
