// SPDX-License-Identifier: MIT
// Laser scans kept compactly for drawing a map once the trajectory is final.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/core/pose2.h"

namespace slam2d {

/// What an occupancy grid reads of each scan of a log (its ranges, bearings, maximum range and
/// sensor offset), without the LaserScan copies: the ranges as 16-bit millimetres when that is
/// lossless for the whole scan (every reading comes back as the same float, bit for bit; an
/// infinite reading is kept as such), else as their floats; the beam geometry the scans share
/// kept once per run of scans that share it.
class CompactScans {
 public:
  void Add(const LaserScan& scan);
  std::size_t size() const { return entries_.size(); }
  /// Scan `i` into `out` (its buffers reused): ranges, angle_min, angle_increment, max_range
  /// and sensor_offset as given to Add, the other fields their defaults.
  void Get(std::size_t i, LaserScan* out) const;
  /// Scans whose ranges are kept in millimetres.
  std::size_t millimetreScans() const { return millimetre_scans_; }
  /// Bytes held (capacity of every buffer).
  std::size_t memoryBytes() const;

 private:
  struct Geometry {
    std::size_t beams;
    double angle_min, angle_increment, max_range;
    Pose2 sensor_offset;
  };
  struct Entry {
    std::size_t offset;      // first reading in mm_ or floats_
    std::uint32_t geometry;  // index into geometries_
    bool millimetres;
  };
  std::vector<Geometry> geometries_;
  std::vector<Entry> entries_;
  std::vector<std::uint16_t> mm_;
  std::vector<float> floats_;
  std::size_t millimetre_scans_ = 0;
  std::vector<std::uint16_t> scratch_;  // one scan's millimetres while adding it
};

}  // namespace slam2d
