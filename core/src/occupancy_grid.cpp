// SPDX-License-Identifier: MIT
#include "slam2d/core/occupancy_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <utility>

#include "occupancy_rays.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

using occupancy_rays::Beam;
using occupancy_rays::CheckOptions;
using occupancy_rays::MemoryLimit;
using occupancy_rays::TraceLength;

/// World bounds of a scan: the sensor and the end of every traced beam.
std::pair<Eigen::Vector2d, Eigen::Vector2d> ScanBounds(const LaserScan& scan,
                                                       const OccupancyGridOptions& options,
                                                       const BeamDirections& beams,
                                                       const Eigen::Vector2d& o, double c,
                                                       double s) {
  Eigen::Vector2d lo = o, hi = o;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    Beam kind;
    const double len = TraceLength(scan, options, scan.ranges[i], &kind);
    if (len < 0.0) continue;
    const Eigen::Vector2d e = o + len * beams.Turned(i, c, s);
    lo = lo.cwiseMin(e);
    hi = hi.cwiseMax(e);
  }
  return {lo, hi};
}

/// A scan's beams in grid coordinates: the sensor at (gx, gy) cells, the beams turned by the
/// sensor's heading (c, s: its cosine and sine).
struct ScanRays {
  const BeamDirections& beams;
  double c, s;
  double gx, gy;
  double inv_res;  ///< cells per m
  int width, height;

  /// The cell beam i reaches after `len` m, clamped to the grid.
  void EndCell(std::size_t i, double len, int* ex, int* ey) const {
    const Eigen::Vector2d d = beams.Turned(i, c, s);
    const double px = gx + len * inv_res * d.x();
    const double py = gy + len * inv_res * d.y();
    *ex = std::clamp(static_cast<int>(std::floor(px)), 0, width - 1);
    *ey = std::clamp(static_cast<int>(std::floor(py)), 0, height - 1);
  }
};

/// The log-odds updates of one scan: each cell changes at most once per scan (its stamp then
/// equals `cur`).
struct CellUpdates {
  float* L;
  std::uint32_t* S;
  std::ptrdiff_t W;  ///< cells per row
  std::uint32_t cur;
  float hit, miss, lmin, lmax;

  void Hit(std::ptrdiff_t k) {
    if (S[k] != cur) {
      S[k] = cur;
      L[k] = std::min(L[k] + hit, lmax);
    }
  }
  void Miss(std::ptrdiff_t k) {
    if (S[k] != cur) {
      S[k] = cur;
      L[k] = std::max(L[k] + miss, lmin);
    }
  }
};

/// Free space along a beam from the sensor cell (inclusive) to the end cell (exclusive for a
/// hit; inclusive for a "no return", which stops at the first cell believed occupied), by
/// Bresenham.
void TraceFree(CellUpdates& cells, int sx, int sy, int ex, int ey, bool no_return) {
  const std::ptrdiff_t W = cells.W;
  int dx = ex - sx, dy = ey - sy;
  const std::ptrdiff_t step_x = dx >= 0 ? 1 : -1;
  const std::ptrdiff_t step_y = dy >= 0 ? W : -W;
  dx = std::abs(dx);
  dy = std::abs(dy);
  std::ptrdiff_t k = sy * W + sx;
  // Walk along the major axis; `err` decides when to take a minor-axis step.
  const bool x_major = dx >= dy;
  const int major = x_major ? dx : dy, minor = x_major ? dy : dx;
  const std::ptrdiff_t step_major = x_major ? step_x : step_y;
  const std::ptrdiff_t step_minor = x_major ? step_y : step_x;
  int err = major / 2;
  const int steps = no_return ? major + 1 : major;
  for (int t = 0; t < steps; ++t) {
    // A "no return" may be a dropout in front of a wall: it stops at the first cell
    // believed occupied rather than erode the wall and clear space behind it.
    if (no_return && cells.L[k] > 0.0f) break;
    cells.Miss(k);
    k += step_major;
    err -= minor;
    if (err < 0) {
      k += step_minor;
      err += major;
    }
  }
}

}  // namespace

void BeamDirections::Update(const LaserScan& scan) {
  const std::size_t n = scan.ranges.size();
  if (cos_.size() == n && angle_min_ == scan.angle_min &&
      angle_increment_ == scan.angle_increment) {
    return;
  }
  cos_.resize(n);
  sin_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    cos_[i] = std::cos(a);
    sin_[i] = std::sin(a);
  }
  angle_min_ = scan.angle_min;
  angle_increment_ = scan.angle_increment;
}

std::size_t OccupancyGridBytes(std::size_t width, std::size_t height) {
  return width * height * (sizeof(float) + sizeof(std::uint32_t));
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options) : options_(options) {
  CheckOptions(options_);
}

OccupancyGrid::OccupancyGrid(const OccupancyGridOptions& options, const Bounds2d& bounds)
    : OccupancyGrid(options) {
  EnsureCovers(bounds.min, bounds.max);
}

std::size_t OccupancyGrid::memoryBytes() const {
  return log_odds_.size() * sizeof(float) + stamp_.size() * sizeof(std::uint32_t);
}

void OccupancyGrid::Reallocate(int cx0, int cy0, int w, int h) {
  // (cx0, cy0): global cell index (origin-independent) of the new lower-left cell.
  const std::size_t bytes = OccupancyGridBytes(static_cast<std::size_t>(w), static_cast<std::size_t>(h));
  const std::size_t limit = MemoryLimit(options_);
  if (bytes > limit) {
    throw Error("occupancy grid of " + std::to_string(w) + " x " + std::to_string(h) +
                " cells at " + std::to_string(options_.resolution) + " m needs " +
                std::to_string(bytes >> 20) + " MiB, more than the limit of " +
                std::to_string(limit >> 20) + " MiB; use a coarser resolution");
  }
  std::vector<float> lo(static_cast<std::size_t>(w) * h, 0.0f);
  std::vector<std::uint32_t> st(static_cast<std::size_t>(w) * h, 0u);
  if (width_ > 0) {
    const int ox = static_cast<int>(std::lround(origin_.x() / options_.resolution)) - cx0;
    const int oy = static_cast<int>(std::lround(origin_.y() / options_.resolution)) - cy0;
    for (int r = 0; r < height_; ++r) {
      const std::size_t src = static_cast<std::size_t>(r) * width_;
      const std::size_t dst = static_cast<std::size_t>(r + oy) * w + ox;
      std::copy_n(log_odds_.begin() + src, width_, lo.begin() + dst);
      std::copy_n(stamp_.begin() + src, width_, st.begin() + dst);
    }
  }
  log_odds_ = std::move(lo);
  stamp_ = std::move(st);
  width_ = w;
  height_ = h;
  origin_ = {cx0 * options_.resolution, cy0 * options_.resolution};
}

void OccupancyGrid::EnsureCovers(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  if (!lo.allFinite() || !hi.allFinite()) throw Error("occupancy grid: non-finite coordinates");
  const double res = options_.resolution;
  // Grid cells are aligned to multiples of the resolution, so maps of one world line up.
  const double kMaxCells = 1e9;
  if (std::abs(lo.x()) / res > kMaxCells || std::abs(lo.y()) / res > kMaxCells ||
      std::abs(hi.x()) / res > kMaxCells || std::abs(hi.y()) / res > kMaxCells) {
    throw Error("occupancy grid: coordinates (" + std::to_string(lo.x()) + ", " +
                std::to_string(lo.y()) + ") .. (" + std::to_string(hi.x()) + ", " +
                std::to_string(hi.y()) + ") m are too far out for " + std::to_string(res) +
                " m cells");
  }
  const long long need_x0 = static_cast<long long>(std::floor(lo.x() / res));
  const long long need_y0 = static_cast<long long>(std::floor(lo.y() / res));
  const long long need_x1 = static_cast<long long>(std::floor(hi.x() / res)) + 1;
  const long long need_y1 = static_cast<long long>(std::floor(hi.y() / res)) + 1;
  long long x0 = need_x0, y0 = need_y0, x1 = need_x1, y1 = need_y1;
  if (width_ > 0) {
    const long long cx0 = std::lround(origin_.x() / res), cy0 = std::lround(origin_.y() / res);
    const long long cx1 = cx0 + width_, cy1 = cy0 + height_;
    if (need_x0 >= cx0 && need_y0 >= cy0 && need_x1 <= cx1 && need_y1 <= cy1) return;
    // Grow with a margin of half the current size so repeated growth stays amortised.
    const long long mx = width_ / 2 + 1, my = height_ / 2 + 1;
    x0 = need_x0 < cx0 ? need_x0 - mx : cx0;
    y0 = need_y0 < cy0 ? need_y0 - my : cy0;
    x1 = need_x1 > cx1 ? need_x1 + mx : cx1;
    y1 = need_y1 > cy1 ? need_y1 + my : cy1;
  }
  const long long w = x1 - x0, h = y1 - y0;
  if (w > std::numeric_limits<int>::max() / 2 || h > std::numeric_limits<int>::max() / 2 ||
      static_cast<double>(w) * static_cast<double>(h) > 4e12) {
    throw Error("occupancy grid of " + std::to_string(w) + " x " + std::to_string(h) +
                " cells at " + std::to_string(res) +
                " m is beyond any memory; use a coarser resolution");
  }
  Reallocate(static_cast<int>(x0), static_cast<int>(y0), static_cast<int>(w), static_cast<int>(h));
}

void OccupancyGrid::InsertScan(const Pose2& T_world_robot, const LaserScan& scan) {
  const Pose2 T_world_sensor = T_world_robot * scan.sensor_offset;
  if (!T_world_sensor.vector().allFinite()) throw Error("occupancy grid: non-finite scan pose");
  const std::size_t n = scan.ranges.size();
  if (n == 0) return;
  beams_.Update(scan);
  const double c = std::cos(T_world_sensor.theta()), s = std::sin(T_world_sensor.theta());
  const Eigen::Vector2d o = T_world_sensor.translation();
  const auto [lo, hi] = ScanBounds(scan, options_, beams_, o, c, s);
  EnsureCovers(lo, hi);  // grows once if needed

  ++scans_;
  const double inv_res = 1.0 / options_.resolution;
  const double gx = (o.x() - origin_.x()) * inv_res, gy = (o.y() - origin_.y()) * inv_res;
  const ScanRays rays{beams_, c, s, gx, gy, inv_res, width_, height_};
  const int sx = std::clamp(static_cast<int>(std::floor(gx)), 0, width_ - 1);
  const int sy = std::clamp(static_cast<int>(std::floor(gy)), 0, height_ - 1);
  CellUpdates cells{log_odds_.data(),
                    stamp_.data(),
                    width_,
                    static_cast<std::uint32_t>(scans_),
                    static_cast<float>(options_.log_odds_hit),
                    static_cast<float>(options_.log_odds_miss),
                    static_cast<float>(options_.clamp_min),
                    static_cast<float>(options_.clamp_max)};
  // Pass 1: endpoints. A cell hit by any beam of this scan is not also cleared by another.
  for (std::size_t i = 0; i < n; ++i) {
    Beam kind;
    const double len = TraceLength(scan, options_, scan.ranges[i], &kind);
    if (kind != Beam::kHit) continue;
    int ex, ey;
    rays.EndCell(i, len, &ex, &ey);
    cells.Hit(static_cast<std::ptrdiff_t>(ey) * cells.W + ex);
  }
  // Pass 2: free space along each beam.
  for (std::size_t i = 0; i < n; ++i) {
    Beam kind;
    const double len = TraceLength(scan, options_, scan.ranges[i], &kind);
    if (len < 0.0) continue;
    int ex, ey;
    rays.EndCell(i, len, &ex, &ey);
    TraceFree(cells, sx, sy, ex, ey, kind != Beam::kHit);
  }
}

double OccupancyGrid::LogOddsAt(const Eigen::Vector2d& p) const {
  const double fx = std::floor((p.x() - origin_.x()) / options_.resolution);
  const double fy = std::floor((p.y() - origin_.y()) / options_.resolution);
  if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) return 0.0;
  return log_odds_[static_cast<std::size_t>(fy) * width_ + static_cast<std::size_t>(fx)];
}

bool OccupancyGrid::ObservedAt(const Eigen::Vector2d& p) const {
  const double fx = std::floor((p.x() - origin_.x()) / options_.resolution);
  const double fy = std::floor((p.y() - origin_.y()) / options_.resolution);
  if (!(fx >= 0 && fy >= 0 && fx < width_ && fy < height_)) return false;
  return stamp_[static_cast<std::size_t>(fy) * width_ + static_cast<std::size_t>(fx)] != 0;
}

MapImage OccupancyGrid::ToMapImage(int padding_cells) const {
  int x0 = width_, y0 = height_, x1 = -1, y1 = -1;
  for (int r = 0; r < height_; ++r) {
    const std::uint32_t* row = stamp_.data() + static_cast<std::size_t>(r) * width_;
    for (int col = 0; col < width_; ++col) {
      if (row[col] == 0) continue;
      x0 = std::min(x0, col), x1 = std::max(x1, col);
      y0 = std::min(y0, r), y1 = std::max(y1, r);
    }
  }
  MapImage map;
  map.resolution = options_.resolution;
  if (x1 < 0) {
    map.width = map.height = 1;
    map.cells = {-1};
    return map;
  }
  const int pad = std::max(0, padding_cells);
  map.width = x1 - x0 + 1 + 2 * pad;
  map.height = y1 - y0 + 1 + 2 * pad;
  map.origin = origin_ + options_.resolution * Eigen::Vector2d(x0 - pad, y0 - pad);
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, std::int8_t{-1});
  for (int r = y0; r <= y1; ++r) {
    for (int col = x0; col <= x1; ++col) {
      const std::size_t k = static_cast<std::size_t>(r) * width_ + col;
      if (stamp_[k] == 0) continue;
      const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds_[k])));
      map.cells[static_cast<std::size_t>(r - y0 + pad) * map.width + (col - x0 + pad)] =
          static_cast<std::int8_t>(std::lround(100.0 * p));
    }
  }
  return map;
}

void ScanBoundsBuilder::Add(const Pose2& T_world_robot, const LaserScan& scan) {
  const Pose2 T = T_world_robot * scan.sensor_offset;
  if (!T.vector().allFinite()) throw Error("occupancy grid: non-finite scan pose");
  const Eigen::Vector2d o = T.translation();
  if (empty_) bounds_.min = bounds_.max = o, empty_ = false;
  bounds_.min = bounds_.min.cwiseMin(o);
  bounds_.max = bounds_.max.cwiseMax(o);
  beams_.Update(scan);
  const double c = std::cos(T.theta()), s = std::sin(T.theta());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    Beam kind;
    const double len = TraceLength(scan, options_, scan.ranges[i], &kind);
    if (len < 0.0) continue;
    const Eigen::Vector2d e = o + len * beams_.Turned(i, c, s);
    bounds_.min = bounds_.min.cwiseMin(e);
    bounds_.max = bounds_.max.cwiseMax(e);
  }
}

Bounds2d ScanBounds(std::span<const PosedScan> scans, const OccupancyGridOptions& options) {
  ScanBoundsBuilder builder(options);
  for (const PosedScan& ps : scans) builder.Add(ps.T_world_robot, ps.scan);
  return builder.bounds();
}

OccupancyGrid BuildOccupancyGrid(std::span<const PosedScan> scans,
                                 const OccupancyGridOptions& options) {
  if (scans.empty()) return OccupancyGrid(options);
  OccupancyGrid grid(options, ScanBounds(scans, options));
  for (const PosedScan& ps : scans) grid.InsertScan(ps.T_world_robot, ps.scan);
  return grid;
}

}  // namespace slam2d
