// SPDX-License-Identifier: MIT
#include "input_monitor.h"

#include <algorithm>
#include <cstdio>

namespace slam2d::pipeline {

void Warnings::Add(const std::string& warning) {
  if (std::find(list_.begin(), list_.end(), warning) == list_.end()) list_.push_back(warning);
}

void InputMonitor::CheckScan(const LaserScan& scan, Warnings& warnings) {
  if (counts_.scans++ == 0) counts_.first_timestamp = scan.timestamp;
  counts_.last_timestamp = scan.timestamp;
  if (scan.timestamp < last_timestamp_) {
    ++counts_.timestamps_backwards;
    warnings.Add("scan timestamps step backwards; scans processed in file order");
  }
  if (counts_.scans > 1 && scan.timestamp > last_timestamp_) {
    const double gap = scan.timestamp - last_timestamp_;
    counts_.longest_time_gap = std::max(counts_.longest_time_gap, gap);
    // Reported, not acted on: tracking across a gap is as across any step, from odometry's
    // motion refined by one scan match against the local map.
    if (gap > checks_.max_time_gap && ++counts_.time_gaps == 1) {
      char buf[240];
      std::snprintf(buf, sizeof buf,
                    "time gaps between scans longer than %g s (the first: %.1f s before the "
                    "scan at t=%.3f): the motion across a gap rests on odometry and one scan match",
                    checks_.max_time_gap, gap, scan.timestamp);
      warnings.Add(buf);
    }
  }
  last_timestamp_ = scan.timestamp;
  if (last_beams_ != 0 && scan.ranges.size() != last_beams_) {
    ++counts_.beam_count_changes;
    warnings.Add("beam count varies between scans");
  }
  last_beams_ = scan.ranges.size();
}

bool InputMonitor::CheckPoints(const LaserScan& scan, std::size_t valid_points,
                               std::size_t min_points, Warnings& warnings) {
  if (valid_points < min_points) {
    ++counts_.empty_scans;
    warnings.Add("some scans have too few valid points (placed by odometry)");
    return false;
  }
  const auto returns = std::count_if(scan.ranges.begin(), scan.ranges.end(),
                                     [&](float r) { return IsValidReading(scan, r); });
  if (static_cast<double>(returns) <
      checks_.min_return_fraction * static_cast<double>(scan.ranges.size())) {
    ++counts_.sparse_scans;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "some scans have returns on fewer than %g%% of their beams (tracked on few "
                  "points)",
                  100.0 * checks_.min_return_fraction);
    warnings.Add(buf);
  }
  return true;
}

}  // namespace slam2d::pipeline
