// SPDX-License-Identifier: MIT
#include "slam2d/core/compact_scans.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace slam2d {
namespace {

constexpr std::uint16_t kInfinite = 0xFFFF;  // a reading of +inf ("no return" in ROS)

float FromMillimetres(std::uint16_t mm) {
  if (mm == kInfinite) return std::numeric_limits<float>::infinity();
  return static_cast<float>(static_cast<double>(mm) / 1000.0);
}

/// True, with `mm` filled, when every reading comes back bit for bit from millimetres.
bool ToMillimetres(const std::vector<float>& ranges, std::vector<std::uint16_t>* mm) {
  mm->clear();
  for (const float r : ranges) {
    std::uint16_t m = kInfinite;
    if (!(std::isinf(r) && r > 0.0f)) {
      if (!(r >= 0.0f && r < 65.5f)) return false;  // NaN, negative or beyond 16 bits
      m = static_cast<std::uint16_t>(std::lround(static_cast<double>(r) * 1000.0));
    }
    if (std::bit_cast<std::uint32_t>(FromMillimetres(m)) != std::bit_cast<std::uint32_t>(r)) {
      return false;
    }
    mm->push_back(m);
  }
  return true;
}

bool SameGeometry(const LaserScan& s, std::size_t beams, double angle_min, double increment,
                  double max_range, const Pose2& offset) {
  return s.ranges.size() == beams && s.angle_min == angle_min &&
         s.angle_increment == increment && s.max_range == max_range &&
         s.sensor_offset.vector() == offset.vector();
}

}  // namespace

void CompactScans::Add(const LaserScan& scan) {
  if (geometries_.empty() ||
      !SameGeometry(scan, geometries_.back().beams, geometries_.back().angle_min,
                    geometries_.back().angle_increment, geometries_.back().max_range,
                    geometries_.back().sensor_offset)) {
    geometries_.push_back({scan.ranges.size(), scan.angle_min, scan.angle_increment,
                           scan.max_range, scan.sensor_offset});
  }
  const auto geometry = static_cast<std::uint32_t>(geometries_.size() - 1);
  std::vector<std::uint16_t>& mm = scratch_;
  if (ToMillimetres(scan.ranges, &mm)) {
    entries_.push_back({mm_.size(), geometry, true});
    mm_.insert(mm_.end(), mm.begin(), mm.end());
    ++millimetre_scans_;
  } else {
    entries_.push_back({floats_.size(), geometry, false});
    floats_.insert(floats_.end(), scan.ranges.begin(), scan.ranges.end());
  }
}

void CompactScans::Get(std::size_t i, LaserScan* out) const {
  const Entry& e = entries_.at(i);
  const Geometry& g = geometries_[e.geometry];
  out->timestamp = out->logger_timestamp = 0.0;
  out->angle_min = g.angle_min;
  out->angle_increment = g.angle_increment;
  out->max_range = g.max_range;
  out->sensor_offset = g.sensor_offset;
  out->pose = out->odometry = Pose2();
  out->has_odometry = true;
  out->sensor.clear();
  out->ranges.resize(g.beams);
  if (e.millimetres) {
    for (std::size_t k = 0; k < g.beams; ++k) out->ranges[k] = FromMillimetres(mm_[e.offset + k]);
  } else {
    std::copy_n(floats_.begin() + static_cast<std::ptrdiff_t>(e.offset), g.beams,
                out->ranges.begin());
  }
}

std::size_t CompactScans::memoryBytes() const {
  return geometries_.capacity() * sizeof(Geometry) + entries_.capacity() * sizeof(Entry) +
         mm_.capacity() * sizeof(std::uint16_t) + floats_.capacity() * sizeof(float);
}

}  // namespace slam2d
