// SPDX-License-Identifier: MIT
#include "slam2d/frontend/preprocess.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "slam2d/core/error.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d {

PointCloud2 Preprocess(const LaserScan& scan, const PreprocessOptions& options) {
  ScanPointsOptions gate;
  gate.min_range = options.min_range;
  gate.max_range = options.max_range;
  PointCloud2 points = ScanToPoints(scan, gate);
  if (options.voxel_size > 0.0) {
    switch (options.voxel_filter) {
      case VoxelFilter::kNone:
        break;
      case VoxelFilter::kGrid2d:
        points = VoxelDownsample(points, options.voxel_size);
        break;
    }
  }
  if (options.isolated_min_neighbors > 0) {
    points = RemoveIsolatedPoints(points, options.isolated_radius, options.isolated_min_neighbors);
  }
  return points;
}

namespace {

using KeyedPoint = std::pair<std::uint64_t, std::uint32_t>;  // (voxel key, point index)

/// Radix sorting pays from about this many points (below, std::sort is quicker).
constexpr std::size_t kRadixSortMinPoints = 256;
constexpr int kRadixBits = 11;

/// `keyed` (point indices ascending) in the order std::sort gives it: a stable LSD radix sort
/// on the voxel key, packed first into the cells of the points' bounding box.
void RadixSortByKey(std::vector<KeyedPoint>& keyed) {
  std::uint32_t i_min = UINT32_MAX, i_max = 0, j_min = UINT32_MAX, j_max = 0;
  for (const KeyedPoint& k : keyed) {
    const auto i = static_cast<std::uint32_t>(k.first >> 32),
               j = static_cast<std::uint32_t>(k.first);
    i_min = std::min(i_min, i);
    i_max = std::max(i_max, i);
    j_min = std::min(j_min, j);
    j_max = std::max(j_max, j);
  }
  const std::uint64_t span_j = std::uint64_t{j_max} - j_min + 1;
  const std::uint64_t cells = (std::uint64_t{i_max} - i_min + 1) * span_j;  // <= 2^64 / 4
  const int bits = std::max(1, static_cast<int>(std::bit_width(cells - 1)));
  std::vector<std::uint64_t> packed(keyed.size()), packed_tmp(keyed.size());
  for (std::size_t n = 0; n < keyed.size(); ++n) {
    const auto i = static_cast<std::uint32_t>(keyed[n].first >> 32),
               j = static_cast<std::uint32_t>(keyed[n].first);
    packed[n] = (std::uint64_t{i} - i_min) * span_j + (j - j_min);
  }
  std::vector<KeyedPoint> tmp(keyed.size());
  std::vector<std::size_t> count(std::size_t{1} << kRadixBits);
  for (int shift = 0; shift < bits; shift += kRadixBits) {
    const std::uint64_t mask = (std::uint64_t{1} << kRadixBits) - 1;
    std::fill(count.begin(), count.end(), 0);
    for (const std::uint64_t k : packed) ++count[(k >> shift) & mask];
    std::size_t sum = 0;
    for (std::size_t& c : count) sum += std::exchange(c, sum);  // exclusive prefix sums
    for (std::size_t n = 0; n < keyed.size(); ++n) {
      const std::size_t to = count[(packed[n] >> shift) & mask]++;
      tmp[to] = keyed[n];
      packed_tmp[to] = packed[n];
    }
    keyed.swap(tmp);
    packed.swap(packed_tmp);
  }
}

}  // namespace

PointCloud2 VoxelDownsample(const PointCloud2& points, double voxel_size) {
  if (!(voxel_size > 0.0) || !std::isfinite(voxel_size)) {
    throw Error("VoxelDownsample: voxel size must be positive and finite");
  }
  const double inv = 1.0 / voxel_size;
  constexpr double kLimit = static_cast<double>(std::numeric_limits<std::int32_t>::max() / 2);
  // (key, point index); the key packs (i, j) so that sorting groups a voxel's points.
  std::vector<KeyedPoint> keyed;
  keyed.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector2d& p = points[k];
    if (!p.allFinite()) continue;
    const double fi = std::floor(p.x() * inv), fj = std::floor(p.y() * inv);
    if (std::abs(fi) > kLimit || std::abs(fj) > kLimit) {
      throw Error("VoxelDownsample: point too far from the origin for the voxel size");
    }
    // Offset to unsigned so that the packed key orders like (i, j).
    const auto i =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(fi) + (std::int64_t{1} << 31));
    const auto j =
        static_cast<std::uint32_t>(static_cast<std::int64_t>(fj) + (std::int64_t{1} << 31));
    keyed.emplace_back((std::uint64_t{i} << 32) | j, static_cast<std::uint32_t>(k));
  }
  if (keyed.size() >= kRadixSortMinPoints) {
    RadixSortByKey(keyed);
  } else {
    std::sort(keyed.begin(), keyed.end());
  }
  PointCloud2 out;
  out.reserve(keyed.size());
  for (std::size_t a = 0; a < keyed.size();) {
    std::size_t b = a;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    while (b < keyed.size() && keyed[b].first == keyed[a].first) sum += points[keyed[b++].second];
    out.push_back(sum / static_cast<double>(b - a));
    a = b;
  }
  return out;
}

PointCloud2 RemoveIsolatedPoints(const PointCloud2& points, double radius,
                                 std::size_t min_neighbors) {
  if (min_neighbors == 0) return points;
  const KdTree2 tree(points);
  PointCloud2 out;
  out.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    // The point itself is among the hits.
    if (tree.Radius(p, radius).size() >= min_neighbors + 1) out.push_back(p);
  }
  return out;
}

}  // namespace slam2d
