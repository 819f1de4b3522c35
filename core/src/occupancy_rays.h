// SPDX-License-Identifier: MIT
// What both occupancy grids (dense and tiled) trace of a beam: its kind and length, and the
// grids' shared checks. Private to core/src.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <string>

#include "slam2d/core/error.h"
#include "slam2d/core/laser_scan.h"
#include "slam2d/core/occupancy_grid.h"

namespace slam2d::occupancy_rays {

enum class Beam { kSkip, kHit, kNoReturn };

inline Beam Classify(const LaserScan& scan, const OccupancyGridOptions& o, double r) {
  if (std::isnan(r) || r <= 0.0) return Beam::kSkip;
  if (std::isinf(r)) return Beam::kNoReturn;  // ROS convention for "no return"
  if (scan.max_range > 0.0 && r >= scan.max_range - 0.01) return Beam::kNoReturn;
  if (o.max_range > 0.0 && r >= o.max_range) return Beam::kNoReturn;
  if (r < o.min_range) return Beam::kSkip;
  return Beam::kHit;
}

/// Length of the beam to trace, or a negative value when nothing is traced.
inline double TraceLength(const LaserScan& scan, const OccupancyGridOptions& o, double r,
                          Beam* kind) {
  *kind = Classify(scan, o, r);
  if (*kind == Beam::kHit) return r;
  if (*kind == Beam::kNoReturn && o.no_return_free_range > 0.0) return o.no_return_free_range;
  return -1.0;
}

inline std::size_t MemoryLimit(const OccupancyGridOptions& o) {
  if (o.max_bytes != 0) return o.max_bytes;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return std::size_t{4} << 30;
  return static_cast<std::size_t>(pages) * static_cast<std::size_t>(page_size) / 2;
}

inline void CheckOptions(const OccupancyGridOptions& o) {
  if (!(o.resolution > 0.0) || !std::isfinite(o.resolution)) {
    throw Error("occupancy grid: resolution must be positive, got " + std::to_string(o.resolution));
  }
  if (!(o.clamp_min < 0.0 && o.clamp_max > 0.0 && o.log_odds_hit > 0.0 && o.log_odds_miss < 0.0)) {
    throw Error("occupancy grid: need clamp_min < 0 < clamp_max, log_odds_hit > 0 > log_odds_miss");
  }
}

}  // namespace slam2d::occupancy_rays
