// SPDX-License-Identifier: MIT
// Streaming reader (and a writer) for CARMEN logs: .clf, .log, .gfs.log, optionally gzipped.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <variant>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/line_reader.h"
#include "slam2d/core/pose2.h"

namespace slam2d {

struct OdometryRecord {
  double timestamp = 0.0;  ///< ipc, s
  double logger_timestamp = 0.0;
  Pose2 pose;
  double tv = 0.0, rv = 0.0, accel = 0.0;  ///< m/s, rad/s, m/s^2
};

struct TruePoseRecord {
  double timestamp = 0.0;
  double logger_timestamp = 0.0;
  Pose2 true_pose;
  Pose2 odometry;
};

struct ParamRecord {
  std::string name;
  std::string value;
};

/// One message of a log. LaserScan covers FLASER, RLASER, ROBOTLASER1 and RAWLASER1..4.
using CarmenRecord = std::variant<LaserScan, OdometryRecord, TruePoseRecord, ParamRecord>;

struct CarmenReadOptions {
  /// "No return" range for FLASER/RLASER, which do not store one. 0 = infer it from the
  /// file: the reading that most often is a scan's maximum in the first scans (81.83 m in
  /// Intel, 50 m in ACES); else no maximum.
  double flaser_max_range = 0.0;
  /// Bearing step of FLASER/RLASER beams, rad; 0 = the default rule (180-degree scanner,
  /// first beam at -pi/2: n odd -> pi / (n - 1), n even -> pi / n). When set, the beams are
  /// centred on the heading: the first is at -(n - 1) * step / 2.
  double flaser_angle_increment = 0.0;
  /// Upper bound on beams per scan: a record claiming more is an error (bounded memory).
  std::size_t max_beams = 100000;
};

/// Streams a CARMEN log record by record; memory does not grow with the log. Known but
/// unused messages (SYNC, NEFF, NMEA-*, GPS*, comments, blank lines) are skipped and counted.
/// Bad lines throw ParseError("FILE:LINE: ..."); the reader stays usable, so a caller may
/// catch, count and continue with the next line.
class CarmenReader {
 public:
  explicit CarmenReader(const std::string& path, CarmenReadOptions options = {});
  /// The next record, or nullopt at end of file.
  std::optional<CarmenRecord> Next();

  /// PARAM values seen so far.
  const std::map<std::string, std::string>& params() const { return params_; }
  std::size_t lineNumber() const { return lines_.lineNumber(); }
  std::size_t skippedLines() const { return skipped_; }
  double flaserMaxRange() const { return options_.flaser_max_range; }
  const std::string& path() const { return lines_.path(); }

 private:
  LaserScan ParseFrontLaser(const std::vector<std::string_view>& f, bool rear);
  LaserScan ParseRobotLaser(const std::vector<std::string_view>& f);
  LaserScan ParseRawLaser(const std::vector<std::string_view>& f);

  LineReader lines_;
  CarmenReadOptions options_;
  std::map<std::string, std::string> params_;
  std::size_t skipped_ = 0;
  std::string line_;
  Pose2 front_offset_, rear_offset_{0.0, 0.0, 3.141592653589793};
  Pose2 last_odometry_;
  bool seen_odometry_ = false;  ///< an ODOM record came before (RAWLASER has no pose)
};

/// Infers the "no return" range of a log's FLASER scans from its first `max_scans` scans
/// (see CarmenReadOptions::flaser_max_range); 0 when none stands out.
double InferFlaserMaxRange(const std::string& path, std::size_t max_scans = 500);

/// Formats one FLASER line (ipc and logger timestamps, hostname "slam2d").
std::string FormatFlaser(const LaserScan& scan);
/// Formats one ODOM line.
std::string FormatOdom(const OdometryRecord& odom);

}  // namespace slam2d
