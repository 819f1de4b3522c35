// SPDX-License-Identifier: MIT
#include "slam2d/core/carmen.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "slam2d/core/error.h"

namespace slam2d {

namespace {

constexpr double kPi = 3.14159265358979323846;
using Fields = std::vector<std::string_view>;

bool IsSkippedMessage(std::string_view tag) {
  return tag == "SYNC" || tag == "NEFF" || tag.starts_with("NMEA") || tag.starts_with("GPS") ||
         tag == "SCANMARK" || tag == "POSITIONLASER" || tag == "SONAR" || tag == "BUMPER" ||
         tag == "IMU" || tag == "VECTORMOVE" || tag == "ROBOTVELOCITY" || tag == "FOLLOWTRAJECTORY" ||
         tag == "BASEVELOCITY" || tag == "ARM" || tag == "PANTILT";
}

}  // namespace

CarmenReader::CarmenReader(const std::string& path, CarmenReadOptions options)
    : lines_(path), options_(options) {
  if (options_.flaser_max_range <= 0.0) options_.flaser_max_range = InferFlaserMaxRange(path);
}

std::optional<CarmenRecord> CarmenReader::Next() {
  while (lines_.Next(line_)) {
    const Fields f = SplitFields(line_);
    if (f.empty() || f[0].front() == '#') {
      ++skipped_;
      continue;
    }
    const std::string_view tag = f[0];
    const std::string trunc = lines_.lastLineUnterminated() ? " (truncated last line?)" : "";
    auto need = [&](std::size_t n) {
      if (f.size() != n) {
        throw ParseError(path(), lineNumber(),
                         std::string(tag) + " needs " + std::to_string(n) + " fields, found " +
                             std::to_string(f.size()) + trunc);
      }
    };
    auto num = [&](std::size_t i, const char* what) { return ParseDouble(f[i], what, lines_); };
    if (tag == "FLASER" || tag == "RLASER") {
      return ParseFrontLaser(f, tag == "RLASER");
    } else if (tag == "ROBOTLASER1" || tag == "ROBOTLASER2") {
      return ParseRobotLaser(f);
    } else if (tag.starts_with("RAWLASER") && tag.size() == 9 && tag[8] >= '1' && tag[8] <= '4') {
      return ParseRawLaser(f);
    } else if (tag == "ODOM") {
      need(10);
      OdometryRecord o;
      o.pose = Pose2(num(1, "x"), num(2, "y"), num(3, "theta"));
      o.tv = num(4, "tv");
      o.rv = num(5, "rv");
      o.accel = num(6, "accel");
      o.timestamp = num(7, "ipc timestamp");
      o.logger_timestamp = num(9, "logger timestamp");
      last_odometry_ = o.pose;
      seen_odometry_ = true;
      return o;
    } else if (tag == "TRUEPOS") {
      need(10);
      TruePoseRecord t;
      t.true_pose = Pose2(num(1, "true x"), num(2, "true y"), num(3, "true theta"));
      t.odometry = Pose2(num(4, "odom x"), num(5, "odom y"), num(6, "odom theta"));
      t.timestamp = num(7, "ipc timestamp");
      t.logger_timestamp = num(9, "logger timestamp");
      return t;
    } else if (tag == "PARAM") {
      if (f.size() < 3) {
        throw ParseError(path(), lineNumber(), "PARAM needs a name and a value" + trunc);
      }
      ParamRecord p;
      p.name = std::string(f[1]);
      // "PARAM name value [host timestamp]": the value is everything before host and stamp.
      const std::size_t end = f.size() >= 5 ? f.size() - 2 : f.size();
      for (std::size_t i = 2; i < end; ++i) {
        if (i > 2) p.value += ' ';
        p.value += std::string(f[i]);
      }
      params_[p.name] = p.value;
      if (p.name == "robot_frontlaser_offset" || p.name == "robot_rearlaser_offset") {
        char* endp = nullptr;
        const double offset = std::strtod(p.value.c_str(), &endp);
        if (endp != p.value.c_str() && std::isfinite(offset)) {
          if (p.name == "robot_frontlaser_offset") {
            front_offset_ = Pose2(offset, 0.0, 0.0);
          } else {
            rear_offset_ = Pose2(offset, 0.0, kPi);
          }
        }
      }
      return p;
    } else if (IsSkippedMessage(tag)) {
      ++skipped_;
      continue;
    }
    throw ParseError(path(), lineNumber(), "unknown CARMEN message '" + std::string(tag) + "'");
  }
  return std::nullopt;
}

// FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname logger_timestamp
LaserScan CarmenReader::ParseFrontLaser(const Fields& f, bool rear) {
  if (f.size() < 2) throw ParseError(path(), lineNumber(), std::string(f[0]) + " has no beam count");
  const auto n = static_cast<std::size_t>(
      ParseInt(f[1], "beam count", lines_, 0, static_cast<long long>(options_.max_beams)));
  if (f.size() != n + 11) {
    throw ParseError(path(), lineNumber(),
                     std::string(f[0]) + " with " + std::to_string(n) + " beams needs " +
                         std::to_string(n + 11) + " fields, found " + std::to_string(f.size()) +
                         (lines_.lastLineUnterminated() ? " (truncated last line?)" : ""));
  }
  LaserScan scan;
  scan.sensor = std::string(f[0]);
  scan.ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    scan.ranges[i] = static_cast<float>(ParseDouble(f[2 + i], "range", lines_));
  }
  // 180-degree front scanners: n odd spans [-90, 90] inclusive, n even is 180/n apart from -90.
  scan.angle_min = -kPi / 2.0;
  scan.angle_increment = (n % 2 == 1 && n > 1) ? kPi / static_cast<double>(n - 1)
                                               : (n > 0 ? kPi / static_cast<double>(n) : 0.0);
  if (options_.flaser_angle_increment > 0.0) {
    scan.angle_increment = options_.flaser_angle_increment;
    scan.angle_min = -0.5 * options_.flaser_angle_increment * static_cast<double>(n > 0 ? n - 1 : 0);
  }
  scan.max_range = options_.flaser_max_range;
  const std::size_t p = 2 + n;
  scan.pose = Pose2(ParseDouble(f[p], "x", lines_), ParseDouble(f[p + 1], "y", lines_),
                    ParseDouble(f[p + 2], "theta", lines_));
  scan.odometry = Pose2(ParseDouble(f[p + 3], "odom x", lines_),
                        ParseDouble(f[p + 4], "odom y", lines_),
                        ParseDouble(f[p + 5], "odom theta", lines_));
  scan.timestamp = ParseDouble(f[p + 6], "ipc timestamp", lines_);
  scan.logger_timestamp = ParseDouble(f[p + 8], "logger timestamp", lines_);
  scan.sensor_offset = rear ? rear_offset_ : front_offset_;
  return scan;
}

namespace {
struct LaserHeader {
  double start_angle, fov, resolution, max_range;
  std::size_t n, remissions, after;  // index of the first field after the remissions
};
}  // namespace

// RAWLASER/ROBOTLASER: laser_type start_angle fov resolution max_range accuracy remission_mode
// n r_1..r_n nr rem_1..rem_nr ...
static LaserHeader ParseLaserHeader(const Fields& f, const LineReader& lines, std::size_t max_beams,
                                    std::size_t tail) {
  auto fail = [&](const std::string& msg) {
    throw ParseError(lines.path(), lines.lineNumber(), std::string(f[0]) + ": " + msg);
  };
  if (f.size() < 10) fail("too few fields (" + std::to_string(f.size()) + ")");
  LaserHeader h{};
  h.start_angle = ParseDouble(f[2], "start angle", lines);
  h.fov = ParseDouble(f[3], "field of view", lines);
  h.resolution = ParseDouble(f[4], "angular resolution", lines);
  h.max_range = ParseDouble(f[5], "maximum range", lines);
  h.n = static_cast<std::size_t>(ParseInt(f[8], "beam count", lines, 0, static_cast<long long>(max_beams)));
  if (f.size() < 10 + h.n) fail("beam count " + std::to_string(h.n) + " exceeds the fields on the line");
  h.remissions = static_cast<std::size_t>(
      ParseInt(f[9 + h.n], "remission count", lines, 0, static_cast<long long>(max_beams)));
  h.after = 10 + h.n + h.remissions;
  if (f.size() != h.after + tail) {
    fail("needs " + std::to_string(h.after + tail) + " fields, found " + std::to_string(f.size()) +
         (lines.lastLineUnterminated() ? " (truncated last line?)" : ""));
  }
  return h;
}

static LaserScan ScanFromHeader(const Fields& f, const LaserHeader& h, const LineReader& lines) {
  LaserScan scan;
  scan.sensor = std::string(f[0]);
  scan.angle_min = h.start_angle;
  scan.angle_increment = h.resolution;
  scan.max_range = h.max_range;
  scan.ranges.resize(h.n);
  for (std::size_t i = 0; i < h.n; ++i) {
    scan.ranges[i] = static_cast<float>(ParseDouble(f[9 + i], "range", lines));
  }
  return scan;
}

// ... laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv forward_safety side_safety
// turn_axis ipc_timestamp ipc_hostname logger_timestamp
LaserScan CarmenReader::ParseRobotLaser(const Fields& f) {
  const LaserHeader h = ParseLaserHeader(f, lines_, options_.max_beams, 14);
  LaserScan scan = ScanFromHeader(f, h, lines_);
  const std::size_t a = h.after;
  const Pose2 laser(ParseDouble(f[a], "laser x", lines_), ParseDouble(f[a + 1], "laser y", lines_),
                    ParseDouble(f[a + 2], "laser theta", lines_));
  const Pose2 robot(ParseDouble(f[a + 3], "robot x", lines_), ParseDouble(f[a + 4], "robot y", lines_),
                    ParseDouble(f[a + 5], "robot theta", lines_));
  scan.pose = robot;
  scan.odometry = robot;
  scan.sensor_offset = robot.between(laser);
  scan.timestamp = ParseDouble(f[a + 11], "ipc timestamp", lines_);
  scan.logger_timestamp = ParseDouble(f[a + 13], "logger timestamp", lines_);
  return scan;
}

// ... ipc_timestamp ipc_hostname logger_timestamp. No pose: the last ODOM pose is used.
LaserScan CarmenReader::ParseRawLaser(const Fields& f) {
  const LaserHeader h = ParseLaserHeader(f, lines_, options_.max_beams, 3);
  LaserScan scan = ScanFromHeader(f, h, lines_);
  scan.pose = last_odometry_;
  scan.odometry = last_odometry_;
  scan.has_odometry = seen_odometry_;
  scan.sensor_offset = front_offset_;
  scan.timestamp = ParseDouble(f[h.after], "ipc timestamp", lines_);
  scan.logger_timestamp = ParseDouble(f[h.after + 2], "logger timestamp", lines_);
  return scan;
}

double InferFlaserMaxRange(const std::string& path, std::size_t max_scans) {
  // The "no return" value is the reading that is most often the largest of a scan.
  LineReader lines(path);
  std::string line;
  std::unordered_map<std::string, std::size_t> max_count;
  std::size_t scans = 0;
  while (scans < max_scans && lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.size() < 3 || (f[0] != "FLASER" && f[0] != "RLASER")) continue;
    const std::size_t n = std::strtoul(std::string(f[1]).c_str(), nullptr, 10);
    double best = -1.0;
    std::string_view best_text;
    for (std::size_t i = 2; i < f.size() && i < 2 + n; ++i) {
      double v = 0.0;
      const std::string_view t = f[i];
      if (std::from_chars(t.data(), t.data() + t.size(), v).ec == std::errc() && v > best) {
        best = v;
        best_text = f[i];
      }
    }
    if (best > 0.0) ++max_count[std::string(best_text)];
    ++scans;
  }
  std::string mode;
  std::size_t count = 0;
  for (const auto& [text, c] : max_count) {
    if (c > count) {
      count = c;
      mode = text;
    }
  }
  // A max that repeats in at least 5% of the scans (and 3 of them) is the sensor's "no return".
  if (scans == 0 || count < 3 || count * 20 < scans) return 0.0;
  return std::strtod(mode.c_str(), nullptr);
}

std::string FormatFlaser(const LaserScan& scan) {
  std::string out = "FLASER " + std::to_string(scan.ranges.size());
  char buf[160];
  for (float r : scan.ranges) {
    std::snprintf(buf, sizeof buf, " %.3f", static_cast<double>(r));
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f %.6f %.6f %.6f %.6f slam2d %.6f", scan.pose.x(),
                scan.pose.y(), scan.pose.theta(), scan.odometry.x(), scan.odometry.y(),
                scan.odometry.theta(), scan.timestamp, scan.logger_timestamp);
  out += buf;
  return out;
}

std::string FormatOdom(const OdometryRecord& o) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "ODOM %.6f %.6f %.6f %.6f %.6f %.6f %.6f slam2d %.6f", o.pose.x(),
                o.pose.y(), o.pose.theta(), o.tv, o.rv, o.accel, o.timestamp, o.logger_timestamp);
  return buf;
}

}  // namespace slam2d
