// SPDX-License-Identifier: MIT
#include "slam2d/core/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/line_reader.h"

namespace slam2d {

Trajectory ReadTum(const std::string& path) {
  LineReader lines(path);
  Trajectory trajectory;
  std::string line;
  while (lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.empty() || f[0].front() == '#') continue;
    if (f.size() != 8) {
      throw ParseError(path, lines.lineNumber(),
                       "TUM line needs 8 fields (stamp x y z qx qy qz qw), found " +
                           std::to_string(f.size()) +
                           (lines.lastLineUnterminated() ? " (truncated last line?)" : ""));
    }
    double v[8];
    static const char* kNames[8] = {"stamp", "x", "y", "z", "qx", "qy", "qz", "qw"};
    for (int i = 0; i < 8; ++i) v[i] = ParseDouble(f[i], kNames[i], lines);
    const double qx = v[4], qy = v[5], qz = v[6], qw = v[7];
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (std::abs(norm - 1.0) > 1e-3) {
      throw ParseError(path, lines.lineNumber(),
                       "quaternion is not unit length (norm " + std::to_string(norm) + ")");
    }
    // Yaw of the quaternion (ZYX convention).
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    trajectory.push_back({v[0], Pose2(v[1], v[2], yaw)});
  }
  return trajectory;
}

void WriteTum(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << "# timestamp x y z qx qy qz qw\n";
    char buf[256];
    for (const StampedPose& p : trajectory) {
      const double h = 0.5 * p.pose.theta();
      std::snprintf(buf, sizeof buf, "%.6f %.9g %.9g 0 0 0 %.9g %.9g\n", p.timestamp, p.pose.x(),
                    p.pose.y(), std::sin(h), std::cos(h));
      out << buf;
    }
  });
}

std::optional<Pose2> PoseAt(const Trajectory& sorted, double t, double max_gap) {
  if (sorted.empty() || t < sorted.front().timestamp || t > sorted.back().timestamp) {
    return std::nullopt;
  }
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t,
                                   [](const StampedPose& p, double s) { return p.timestamp < s; });
  if (it->timestamp == t) return it->pose;
  const auto prev = it - 1;  // it != begin since t > front
  const double dt = it->timestamp - prev->timestamp;
  if (dt > max_gap || dt <= 0.0) return std::nullopt;
  return Interpolate(prev->pose, it->pose, (t - prev->timestamp) / dt);
}

}  // namespace slam2d
