// SPDX-License-Identifier: MIT
#include "slam2d/core/tiled_occupancy_grid.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>

#include "occupancy_rays.h"
#include "slam2d/core/error.h"

namespace slam2d {

using occupancy_rays::Beam;
using occupancy_rays::TraceLength;

namespace {
constexpr int kMask = TiledOccupancyGrid::kTileSize - 1;
constexpr int kCells = TiledOccupancyGrid::kTileSize * TiledOccupancyGrid::kTileSize;
constexpr double kMaxCells = 1e9;  // as OccupancyGrid: farther coordinates are refused
}  // namespace

struct TiledOccupancyGrid::Tile {
  std::array<std::uint16_t, kCells> cells{};  // LogOddsTable indices, row-major
  std::array<std::uint64_t, kCells / 64> updated{};  // bit per cell: updated by scan `scan`
  std::uint32_t scan = 0;

  /// Clears the once-per-scan bits when scan `cur` first touches the tile.
  void StartScan(std::uint32_t cur) {
    if (scan != cur) {
      updated.fill(0);
      scan = cur;
    }
  }
  /// True the first time cell k is touched since StartScan.
  bool FirstTouch(int k) {
    const std::uint64_t bit = std::uint64_t{1} << (k & 63);
    if (updated[k >> 6] & bit) return false;
    updated[k >> 6] |= bit;
    return true;
  }
};

LogOddsTable::LogOddsTable(const OccupancyGridOptions& o)
    : hit_(static_cast<float>(o.log_odds_hit)),
      miss_(static_cast<float>(o.log_odds_miss)),
      min_(static_cast<float>(o.clamp_min)),
      max_(static_cast<float>(o.clamp_max)) {
  value_.push_back(0.0f);
  occupancy_.push_back(-1);
  after_hit_.push_back(0);
  after_miss_.push_back(0);
}

std::uint16_t LogOddsTable::Intern(float v) {
  const auto bits = std::bit_cast<std::uint32_t>(v);
  if (const auto it = index_.find(bits); it != index_.end()) return it->second;
  if (value_.size() > 0xFFFF) {
    throw Error("occupancy grid: more than 65,535 distinct log-odds values");
  }
  const auto i = static_cast<std::uint16_t>(value_.size());
  value_.push_back(v);
  const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(v)));
  occupancy_.push_back(static_cast<std::int8_t>(std::lround(100.0 * p)));
  after_hit_.push_back(0);
  after_miss_.push_back(0);
  index_.emplace(bits, i);
  return i;
}

TiledOccupancyGrid::TiledOccupancyGrid(const OccupancyGridOptions& options)
    : options_(options), table_(options) {
  occupancy_rays::CheckOptions(options_);
  byte_limit_ = occupancy_rays::MemoryLimit(options_);
}

TiledOccupancyGrid::TiledOccupancyGrid(const OccupancyGridOptions& options, const Bounds2d& b)
    : TiledOccupancyGrid(options) {
  const double res = options_.resolution;
  if (!b.min.allFinite() || !b.max.allFinite()) throw Error("occupancy grid: non-finite bounds");
  for (const double v : {b.min.x(), b.min.y(), b.max.x(), b.max.y()}) {
    if (std::abs(v) / res > kMaxCells) {
      throw Error("occupancy grid: bounds at " + std::to_string(v) + " m are too far out for " +
                  std::to_string(res) + " m cells");
    }
  }
  // As OccupancyGrid::EnsureCovers: cells aligned to multiples of the resolution.
  const long long x0 = static_cast<long long>(std::floor(b.min.x() / res));
  const long long y0 = static_cast<long long>(std::floor(b.min.y() / res));
  width_ = static_cast<int>(static_cast<long long>(std::floor(b.max.x() / res)) + 1 - x0);
  height_ = static_cast<int>(static_cast<long long>(std::floor(b.max.y() / res)) + 1 - y0);
  origin_ = {static_cast<int>(x0) * res, static_cast<int>(y0) * res};
  clamped_ = true;
  GrowDirectory(0, 0);
  GrowDirectory((width_ - 1) >> kTileBits, (height_ - 1) >> kTileBits);
}

TiledOccupancyGrid::~TiledOccupancyGrid() = default;
TiledOccupancyGrid::TiledOccupancyGrid(TiledOccupancyGrid&&) noexcept = default;
TiledOccupancyGrid& TiledOccupancyGrid::operator=(TiledOccupancyGrid&&) noexcept = default;

std::size_t TiledOccupancyGrid::memoryBytes() const {
  return tile_count_ * sizeof(Tile) + tiles_.size() * sizeof(tiles_[0]) +
         table_.size() * (sizeof(float) + 1 + 2 * sizeof(std::uint16_t) + 16);
}

void TiledOccupancyGrid::GrowDirectory(int tx, int ty) {
  if (!tiles_.empty() && tx >= tx0_ && ty >= ty0_ && tx < tx0_ + tiles_x_ &&
      ty < ty0_ + tiles_y_) {
    return;
  }
  int x0 = tx, y0 = ty, x1 = tx + 1, y1 = ty + 1;
  if (!tiles_.empty()) {
    // Grow by half the current size so that repeated growth stays amortised.
    x0 = tx < tx0_ ? tx - tiles_x_ / 2 : tx0_;
    y0 = ty < ty0_ ? ty - tiles_y_ / 2 : ty0_;
    x1 = tx >= tx0_ + tiles_x_ ? tx + 1 + tiles_x_ / 2 : tx0_ + tiles_x_;
    y1 = ty >= ty0_ + tiles_y_ ? ty + 1 + tiles_y_ / 2 : ty0_ + tiles_y_;
  }
  std::vector<std::unique_ptr<Tile>> grown(static_cast<std::size_t>(x1 - x0) * (y1 - y0));
  for (int j = 0; j < tiles_y_; ++j) {
    for (int i = 0; i < tiles_x_; ++i) {
      grown[static_cast<std::size_t>(j + ty0_ - y0) * (x1 - x0) + (i + tx0_ - x0)] =
          std::move(tiles_[static_cast<std::size_t>(j) * tiles_x_ + i]);
    }
  }
  tiles_ = std::move(grown);
  tx0_ = x0, ty0_ = y0, tiles_x_ = x1 - x0, tiles_y_ = y1 - y0;
}

TiledOccupancyGrid::Tile& TiledOccupancyGrid::TileAt(int x, int y) {
  const int tx = x >> kTileBits, ty = y >> kTileBits;  // arithmetic shift: floor division
  if (cached_ != nullptr && tx == cached_tx_ && ty == cached_ty_) return *cached_;
  GrowDirectory(tx, ty);
  std::unique_ptr<Tile>& t =
      tiles_[static_cast<std::size_t>(ty - ty0_) * tiles_x_ + (tx - tx0_)];
  if (!t) {
    const std::size_t bytes = (tile_count_ + 1) * sizeof(Tile);
    if (bytes > byte_limit_) {
      throw Error("occupancy grid: " + std::to_string(tile_count_ + 1) + " tiles need " +
                  std::to_string(bytes >> 20) + " MiB, more than the limit of " +
                  std::to_string(byte_limit_ >> 20) + " MiB; use a coarser resolution");
    }
    t = std::make_unique<Tile>();
    ++tile_count_;
  }
  cached_ = t.get(), cached_tx_ = tx, cached_ty_ = ty;
  return *t;
}

const TiledOccupancyGrid::Tile* TiledOccupancyGrid::FindTile(int x, int y) const {
  const int tx = (x >> kTileBits) - tx0_, ty = (y >> kTileBits) - ty0_;
  if (tx < 0 || ty < 0 || tx >= tiles_x_ || ty >= tiles_y_) return nullptr;
  return tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx].get();
}

void TiledOccupancyGrid::Hit(int x, int y) {
  Tile& t = TileAt(x, y);
  const int k = ((y & kMask) << kTileBits) | (x & kMask);
  t.StartScan(static_cast<std::uint32_t>(scans_));
  if (t.FirstTouch(k)) t.cells[k] = table_.AfterHit(t.cells[k]);
}

/// OccupancyGrid's TraceFree on tiles: the same Bresenham walk, cell for cell. The tile (and its
/// once-per-scan bits) is looked up only when the walk enters another tile.
void TiledOccupancyGrid::TraceFree(int sx, int sy, int ex, int ey, bool no_return) {
  int dx = ex - sx, dy = ey - sy;
  const int step_x = dx >= 0 ? 1 : -1, step_y = dy >= 0 ? 1 : -1;
  dx = std::abs(dx);
  dy = std::abs(dy);
  const bool x_major = dx >= dy;
  const int major = x_major ? dx : dy, minor = x_major ? dy : dx;
  // A step along the major axis, and the minor-axis step `err` calls for.
  const int major_x = x_major ? step_x : 0, major_y = x_major ? 0 : step_y;
  const int minor_x = x_major ? 0 : step_x, minor_y = x_major ? step_y : 0;
  int err = major / 2;
  const int steps = no_return ? major + 1 : major;
  const auto cur = static_cast<std::uint32_t>(scans_);
  int x = sx, y = sy;
  Tile* tile = nullptr;
  int tx = 0, ty = 0;
  for (int t = 0; t < steps; ++t) {
    if (tile == nullptr || (x >> kTileBits) != tx || (y >> kTileBits) != ty) {
      tile = &TileAt(x, y);
      tx = x >> kTileBits, ty = y >> kTileBits;
      tile->StartScan(cur);
    }
    const int k = ((y & kMask) << kTileBits) | (x & kMask);
    std::uint16_t& cell = tile->cells[k];
    if (no_return && table_.value(cell) > 0.0f) break;
    if (tile->FirstTouch(k)) cell = table_.AfterMiss(cell);
    x += major_x, y += major_y;
    err -= minor;
    if (err < 0) {
      x += minor_x, y += minor_y;
      err += major;
    }
  }
}

void TiledOccupancyGrid::EndCell(double px, double py, int* ex, int* ey) const {
  double fx = std::floor(px), fy = std::floor(py);
  if (clamped_) {
    fx = std::clamp(fx, 0.0, static_cast<double>(width_ - 1));
    fy = std::clamp(fy, 0.0, static_cast<double>(height_ - 1));
  } else if (!(std::abs(fx) <= kMaxCells && std::abs(fy) <= kMaxCells)) {
    throw Error("occupancy grid: a beam ends more than 1e9 cells from the origin");
  }
  *ex = static_cast<int>(fx);
  *ey = static_cast<int>(fy);
}

void TiledOccupancyGrid::InsertScan(const Pose2& T_world_robot, const LaserScan& scan) {
  const Pose2 T_world_sensor = T_world_robot * scan.sensor_offset;
  if (!T_world_sensor.vector().allFinite()) throw Error("occupancy grid: non-finite scan pose");
  const std::size_t n = scan.ranges.size();
  if (n == 0) return;
  beams_.Update(scan);
  const double c = std::cos(T_world_sensor.theta()), s = std::sin(T_world_sensor.theta());
  const Eigen::Vector2d o = T_world_sensor.translation();
  ++scans_;
  const double inv_res = 1.0 / options_.resolution;
  const double gx = (o.x() - origin_.x()) * inv_res, gy = (o.y() - origin_.y()) * inv_res;
  int sx, sy;
  EndCell(gx, gy, &sx, &sy);
  auto end_cell = [&](std::size_t i, double len, int* ex, int* ey) {
    const Eigen::Vector2d d = beams_.Turned(i, c, s);
    EndCell(gx + len * inv_res * d.x(), gy + len * inv_res * d.y(), ex, ey);
  };
  // Pass 1: endpoints. A cell hit by any beam of this scan is not also cleared by another.
  for (std::size_t i = 0; i < n; ++i) {
    Beam kind;
    const double len = TraceLength(scan, options_, scan.ranges[i], &kind);
    if (kind != Beam::kHit) continue;
    int ex, ey;
    end_cell(i, len, &ex, &ey);
    Hit(ex, ey);
  }
  // Pass 2: free space along each beam.
  for (std::size_t i = 0; i < n; ++i) {
    Beam kind;
    const double len = TraceLength(scan, options_, scan.ranges[i], &kind);
    if (len < 0.0) continue;
    int ex, ey;
    end_cell(i, len, &ex, &ey);
    TraceFree(sx, sy, ex, ey, kind != Beam::kHit);
  }
}

std::uint16_t TiledOccupancyGrid::CellAt(const Eigen::Vector2d& p) const {
  const double fx = std::floor((p.x() - origin_.x()) / options_.resolution);
  const double fy = std::floor((p.y() - origin_.y()) / options_.resolution);
  if (!(std::abs(fx) <= kMaxCells && std::abs(fy) <= kMaxCells)) return 0;
  const int x = static_cast<int>(fx), y = static_cast<int>(fy);
  const Tile* t = FindTile(x, y);
  return t == nullptr ? 0 : t->cells[((y & kMask) << kTileBits) | (x & kMask)];
}

double TiledOccupancyGrid::LogOddsAt(const Eigen::Vector2d& p) const {
  return table_.value(CellAt(p));
}

bool TiledOccupancyGrid::ObservedAt(const Eigen::Vector2d& p) const { return CellAt(p) != 0; }

bool TiledOccupancyGrid::ObservedBox(Box* box) const {
  bool any = false;
  for (int j = 0; j < tiles_y_; ++j) {
    for (int i = 0; i < tiles_x_; ++i) {
      const Tile* t = tiles_[static_cast<std::size_t>(j) * tiles_x_ + i].get();
      if (t == nullptr) continue;
      const int bx = (tx0_ + i) * kTileSize, by = (ty0_ + j) * kTileSize;
      for (int k = 0; k < kCells; ++k) {
        if (t->cells[k] == 0) continue;
        const int x = bx + (k & kMask), y = by + (k >> kTileBits);
        if (!any) *box = {x, y, x, y}, any = true;
        box->x0 = std::min(box->x0, x), box->x1 = std::max(box->x1, x);
        box->y0 = std::min(box->y0, y), box->y1 = std::max(box->y1, y);
      }
    }
  }
  return any;
}

MapRows TiledOccupancyGrid::Rows(int padding_cells) const {
  MapRows rows;
  rows.resolution = options_.resolution;
  Box box{};
  if (!ObservedBox(&box)) {
    rows.width = rows.height = 1;
    rows.fill = [](int, std::int8_t* out) { out[0] = -1; };
    return rows;
  }
  const int pad = std::max(0, padding_cells);
  const int x0 = box.x0 - pad, y0 = box.y0 - pad;
  rows.width = box.x1 - box.x0 + 1 + 2 * pad;
  rows.height = box.y1 - box.y0 + 1 + 2 * pad;
  rows.origin = origin_ + options_.resolution * Eigen::Vector2d(x0, y0);
  rows.fill = [this, x0, y0, w = rows.width](int row, std::int8_t* out) {
    const int y = y0 + row;
    for (int col = 0; col < w;) {
      const int x = x0 + col;
      const int run = std::min(w - col, kTileSize - (x & kMask));  // cells left in this tile
      const Tile* t = FindTile(x, y);
      if (t == nullptr) {
        std::fill_n(out + col, run, std::int8_t{-1});
      } else {
        const std::uint16_t* cells = t->cells.data() + ((y & kMask) << kTileBits) + (x & kMask);
        for (int i = 0; i < run; ++i) out[col + i] = table_.occupancy(cells[i]);
      }
      col += run;
    }
  };
  return rows;
}

MapImage TiledOccupancyGrid::ToMapImage(int padding_cells) const {
  const MapRows rows = Rows(padding_cells);
  MapImage map;
  map.resolution = rows.resolution;
  map.origin = rows.origin;
  map.width = rows.width;
  map.height = rows.height;
  map.cells.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int r = 0; r < map.height; ++r) {
    rows.fill(r, map.cells.data() + static_cast<std::size_t>(r) * map.width);
  }
  return map;
}

TiledOccupancyGrid BuildTiledOccupancyGrid(std::span<const PosedScan> scans,
                                           const OccupancyGridOptions& options) {
  if (scans.empty()) return TiledOccupancyGrid(options);
  TiledOccupancyGrid grid(options, ScanBounds(scans, options));
  for (const PosedScan& ps : scans) grid.InsertScan(ps.T_world_robot, ps.scan);
  return grid;
}

}  // namespace slam2d
