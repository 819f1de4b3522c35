// SPDX-License-Identifier: MIT
// The input checks: what in a log is degraded (stamps stepping back, gaps, changing beam
// counts, scans with few returns), counted and said once each. No estimate depends on them.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d::pipeline {

/// Warnings for the report, each said once, in the order first raised.
class Warnings {
 public:
  void Add(const std::string& warning);
  const std::vector<std::string>& list() const { return list_; }

 private:
  std::vector<std::string> list_;
};

/// Counts of degraded input, for PipelineStats.
struct InputCounts {
  std::size_t scans = 0, empty_scans = 0, sparse_scans = 0, timestamps_backwards = 0;
  std::size_t beam_count_changes = 0, time_gaps = 0;
  double longest_time_gap = 0.0;  ///< s
  double first_timestamp = 0.0, last_timestamp = 0.0;
};

class InputMonitor {
 public:
  explicit InputMonitor(const InputChecks& checks) : checks_(checks) {}

  /// Checks a scan's stamp and beam count against the previous scan's.
  void CheckScan(const LaserScan& scan, Warnings& warnings);
  /// Checks what preprocessing kept of the scan: returns whether its `valid_points` reach
  /// `min_points` (enough to track), and counts scans with few returns.
  bool CheckPoints(const LaserScan& scan, std::size_t valid_points, std::size_t min_points,
                   Warnings& warnings);

  const InputCounts& counts() const { return counts_; }

 private:
  InputChecks checks_;
  double last_timestamp_ = -INFINITY;
  std::size_t last_beams_ = 0;
  InputCounts counts_;
};

}  // namespace slam2d::pipeline
