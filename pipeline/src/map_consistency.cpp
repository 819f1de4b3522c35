// SPDX-License-Identifier: MIT
#include "slam2d/pipeline/map_consistency.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <unordered_map>
#include <utility>

#include "slam2d/core/error.h"

namespace slam2d {
namespace {

using Keyframes = std::span<const ConsistencyKeyframe>;

std::int64_t CellKey(std::int64_t cx, std::int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

std::int64_t Floor(double v, double cell) {
  return static_cast<std::int64_t>(std::floor(v / cell));
}

/// Keyframe positions binned in cells of view_radius: the neighbours of a position lie in the
/// 3 x 3 cells around it.
class PositionIndex {
 public:
  PositionIndex(Keyframes keyframes, double cell) : cell_(cell) {
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      const Eigen::Vector2d p = keyframes[k].T_world_robot.translation();
      cells_[CellKey(Floor(p.x(), cell), Floor(p.y(), cell))].push_back(k);
    }
  }
  template <typename F>
  void ForNear(const Eigen::Vector2d& p, F&& f) const {
    const std::int64_t cx = Floor(p.x(), cell_), cy = Floor(p.y(), cell_);
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = cells_.find(CellKey(cx + dx, cy + dy));
        if (it == cells_.end()) continue;
        for (std::size_t k : it->second) f(k);
      }
    }
  }

 private:
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> cells_;
};

/// The views of keyframe i: the nearest keyframe of each other traversal within view_radius
/// and min_time_gap away, nearest first, at most max_views.
std::vector<std::size_t> ViewsOf(Keyframes kf, const PositionIndex& index, std::size_t i,
                                 const MapConsistencyOptions& o) {
  const Eigen::Vector2d p = kf[i].T_world_robot.translation();
  std::vector<std::pair<std::size_t, double>> near;  // (keyframe, distance)
  index.ForNear(p, [&](std::size_t j) {
    if (std::abs(kf[j].timestamp - kf[i].timestamp) < o.min_time_gap) return;
    const double d = (kf[j].T_world_robot.translation() - p).norm();
    if (d <= o.view_radius) near.emplace_back(j, d);
  });
  std::sort(near.begin(), near.end());
  std::vector<std::pair<double, std::size_t>> nearest;  // (distance, keyframe) per traversal
  for (std::size_t a = 0; a < near.size(); ++a) {
    if (a == 0 || near[a].first - near[a - 1].first > static_cast<std::size_t>(o.traversal_gap)) {
      nearest.emplace_back(near[a].second, near[a].first);
    } else if (near[a].second < nearest.back().first) {
      nearest.back() = {near[a].second, near[a].first};
    }
  }
  std::sort(nearest.begin(), nearest.end());
  std::vector<std::size_t> views;
  for (const auto& [d, j] : nearest) {
    if (views.size() >= static_cast<std::size_t>(o.max_views)) break;
    views.push_back(j);
  }
  return views;
}

/// A contradicted endpoint before grouping: where, whose, and who saw through it.
struct Contradiction {
  Eigen::Vector2d p;
  std::size_t keyframe;
  std::size_t viewers_begin, viewers_end;  ///< into Found::viewers
};

struct Found {
  std::size_t tested = 0;
  std::vector<Contradiction> list;
  std::vector<std::size_t> viewers;
};

/// The world frame in a view's sensor frame, as a matrix: no trigonometry per point.
struct SensorFromWorld {
  Eigen::Matrix2d R;
  Eigen::Vector2d t;
  explicit SensorFromWorld(const ConsistencyKeyframe& k) {
    const Pose2 T = (k.T_world_robot * k.view->T_robot_sensor).inverse();
    R = T.rotation();
    t = T.translation();
  }
  Eigen::Vector2d operator()(const Eigen::Vector2d& p_world) const { return R * p_world + t; }
};

/// Whether keyframe `own`, of the same traversal as the point's, hits world point p.
bool OwnHit(Keyframes kf, std::size_t own, const Eigen::Vector2d& p, double margin) {
  return ClassifyInSensorFrame(*kf[own].view, SensorFromWorld(kf[own])(p), margin) == Seen::kHit;
}

void TestKeyframe(Keyframes kf, std::size_t i, const std::vector<std::size_t>& views,
                  const MapConsistencyOptions& o, Found& found) {
  const RangeView& v = *kf[i].view;
  const Pose2 T_world_sensor = kf[i].T_world_robot * v.T_robot_sensor;
  const Eigen::Matrix2d R = T_world_sensor.rotation();
  const Eigen::Vector2d t = T_world_sensor.translation();
  std::vector<SensorFromWorld> to_view;
  for (std::size_t j : views) to_view.emplace_back(kf[j]);
  const std::size_t off = static_cast<std::size_t>(std::max(o.own_offset, 1));
  const std::size_t stride = static_cast<std::size_t>(std::max(o.beam_stride, 1));
  std::vector<std::size_t> through_views;
  for (std::size_t b = 0; b < v.ranges.size(); b += stride) {
    const double r = v.ranges[b];
    if (std::isnan(r) || r > o.max_point_range) continue;
    const double a = v.angle_min + static_cast<double>(b) * v.angle_increment;
    const Eigen::Vector2d p = R * Eigen::Vector2d(r * std::cos(a), r * std::sin(a)) + t;
    int through = 0, hit = 0;
    through_views.clear();
    for (std::size_t k = 0; k < views.size(); ++k) {
      const Seen s = ClassifyInSensorFrame(*kf[views[k]].view, to_view[k](p), o.margin);
      if (s == Seen::kThrough) {
        ++through;
        through_views.push_back(views[k]);
      } else if (s == Seen::kHit) {
        ++hit;
      }
    }
    if (through + hit == 0) continue;
    ++found.tested;
    if (through <= hit) continue;
    const bool own = (i >= off && OwnHit(kf, i - off, p, o.margin)) ||
                     (i + off < kf.size() && OwnHit(kf, i + off, p, o.margin));
    if (!own) continue;
    const std::size_t begin = found.viewers.size();
    found.viewers.insert(found.viewers.end(), through_views.begin(), through_views.end());
    found.list.push_back({p, i, begin, found.viewers.size()});
  }
}

/// Distinct runs of indices no more than `gap` apart.
std::size_t Traversals(std::vector<std::size_t> ids, std::size_t gap) {
  std::sort(ids.begin(), ids.end());
  std::size_t runs = 0;
  for (std::size_t a = 0; a < ids.size(); ++a) runs += a == 0 || ids[a] - ids[a - 1] > gap;
  return runs;
}

std::vector<std::size_t> Unique(std::vector<std::size_t> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// The region of contradictions `members` (indices into found.list), or none when it fails a
/// test of the options.
std::optional<InconsistentRegion> MakeRegion(const Found& found,
                                             const std::vector<std::size_t>& members,
                                             const MapConsistencyOptions& o) {
  if (members.size() < static_cast<std::size_t>(o.min_beams)) return std::nullopt;
  InconsistentRegion r;
  r.beams = members.size();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  r.min = r.max = found.list[members.front()].p;
  std::vector<std::size_t> keyframes, viewers;
  for (std::size_t m : members) {
    const Contradiction& c = found.list[m];
    mean += c.p;
    r.min = r.min.cwiseMin(c.p);
    r.max = r.max.cwiseMax(c.p);
    keyframes.push_back(c.keyframe);
    viewers.insert(viewers.end(),
                   found.viewers.begin() + static_cast<std::ptrdiff_t>(c.viewers_begin),
                   found.viewers.begin() + static_cast<std::ptrdiff_t>(c.viewers_end));
  }
  r.centre = mean / static_cast<double>(members.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t m : members) {
    const Eigen::Vector2d d = found.list[m].p - r.centre;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(members.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);  // the largest eigenvalue's
  double lo = 0.0, hi = 0.0;
  for (std::size_t m : members) {
    const double s = axis.dot(found.list[m].p - r.centre);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  r.length = hi - lo;
  r.width = 4.0 * std::sqrt(std::max(eig.eigenvalues()(0), 0.0));
  r.keyframes = Unique(std::move(keyframes));
  r.viewers = Unique(std::move(viewers));
  std::vector<std::size_t> all = r.keyframes;
  all.insert(all.end(), r.viewers.begin(), r.viewers.end());
  r.traversals = Traversals(Unique(std::move(all)), static_cast<std::size_t>(o.traversal_gap));
  const std::size_t min_kf = static_cast<std::size_t>(o.min_keyframes);
  if (r.keyframes.size() < min_kf || r.viewers.size() < min_kf || r.traversals < 2) {
    return std::nullopt;
  }
  if (r.length < o.min_length || r.length < o.min_elongation * r.width) return std::nullopt;
  return r;
}

/// A cell of the region grid: its contradictions and the direction they run in.
struct RegionCell {
  std::vector<std::size_t> members;  ///< indices into Found::list
  std::int64_t cx = 0, cy = 0;
  bool linear = false;  ///< enough points, spread min_cell_linearity times more along than across
  double direction = 0.0;  ///< rad in [0, pi): of the main axis
};

void FitDirection(const Found& found, const MapConsistencyOptions& o, RegionCell& cell) {
  if (cell.members.size() < static_cast<std::size_t>(std::max(o.min_cell_beams, 3))) return;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t m : cell.members) mean += found.list[m].p;
  mean /= static_cast<double>(cell.members.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (std::size_t m : cell.members) {
    const Eigen::Vector2d d = found.list[m].p - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const double across = std::max(eig.eigenvalues()(0), 0.0), along = eig.eigenvalues()(1);
  cell.linear = along >= o.min_cell_linearity * o.min_cell_linearity * across && along > 0.0;
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  cell.direction = std::atan2(axis.y(), axis.x());
  if (cell.direction < 0.0) cell.direction += std::numbers::pi;
  if (cell.direction >= std::numbers::pi) cell.direction -= std::numbers::pi;
}

bool SameDirection(const RegionCell& a, const RegionCell& b, double max_bend) {
  const double d = std::abs(a.direction - b.direction);
  return std::min(d, std::numbers::pi - d) <= max_bend;
}

/// Groups: cells of region_cell whose contradictions run along a line (RegionCell::linear)
/// join their 8-neighbours that run the same way (within max_bend), so that a group is one
/// straight stretch of structure; returns each group's contradictions (indices into
/// found.list).
std::vector<std::vector<std::size_t>> Group(const Found& found, const MapConsistencyOptions& o) {
  std::unordered_map<std::int64_t, RegionCell> cells;
  std::vector<std::int64_t> keys;  // in first-seen order: deterministic
  for (std::size_t m = 0; m < found.list.size(); ++m) {
    const Eigen::Vector2d& p = found.list[m].p;
    const std::int64_t cx = Floor(p.x(), o.region_cell), cy = Floor(p.y(), o.region_cell);
    RegionCell& cell = cells[CellKey(cx, cy)];
    if (cell.members.empty()) {
      keys.push_back(CellKey(cx, cy));
      cell.cx = cx;
      cell.cy = cy;
    }
    cell.members.push_back(m);
  }
  for (std::int64_t key : keys) FitDirection(found, o, cells[key]);
  std::unordered_map<std::int64_t, bool> visited;
  std::vector<std::vector<std::size_t>> groups;
  for (std::int64_t start : keys) {
    if (!cells[start].linear || visited[start]) continue;
    std::vector<std::size_t> members;
    std::vector<std::int64_t> stack{start};
    visited[start] = true;
    while (!stack.empty()) {
      const RegionCell& cell = cells[stack.back()];
      stack.pop_back();
      members.insert(members.end(), cell.members.begin(), cell.members.end());
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dx = -1; dx <= 1; ++dx) {
          const std::int64_t n = CellKey(cell.cx + dx, cell.cy + dy);
          const auto it = cells.find(n);
          if (it == cells.end() || !it->second.linear || visited[n] ||
              !SameDirection(cell, it->second, o.max_bend)) {
            continue;
          }
          visited[n] = true;
          stack.push_back(n);
        }
      }
    }
    std::sort(members.begin(), members.end());
    groups.push_back(std::move(members));
  }
  return groups;
}

}  // namespace

MapConsistency CheckMapConsistency(std::span<const ConsistencyKeyframe> keyframes,
                                   const MapConsistencyOptions& options) {
  if (!(options.view_radius > 0.0) || !(options.region_cell > 0.0) || !(options.margin >= 0.0)) {
    throw Error("map consistency: view_radius and region_cell must be > 0, margin >= 0");
  }
  for (const ConsistencyKeyframe& k : keyframes) {
    if (k.view == nullptr) throw Error("map consistency: a keyframe without its scan's view");
  }
  const PositionIndex index(keyframes, options.view_radius);
  Found found;
  for (std::size_t i = 0; i < keyframes.size(); ++i) {
    const std::vector<std::size_t> views = ViewsOf(keyframes, index, i, options);
    if (!views.empty()) TestKeyframe(keyframes, i, views, options, found);
  }
  MapConsistency out;
  out.tested = found.tested;
  out.contradicted = found.list.size();
  out.points.reserve(found.list.size());
  for (const Contradiction& c : found.list) out.points.push_back({c.p, -1});
  std::vector<std::pair<InconsistentRegion, std::vector<std::size_t>>> regions;
  for (std::vector<std::size_t>& members : Group(found, options)) {
    if (auto r = MakeRegion(found, members, options)) regions.emplace_back(*r, std::move(members));
  }
  std::stable_sort(regions.begin(), regions.end(),
                   [](const auto& a, const auto& b) { return a.first.beams > b.first.beams; });
  std::size_t in_regions = 0;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    for (std::size_t m : regions[r].second) out.points[m].region = static_cast<int>(r);
    in_regions += regions[r].first.beams;
    out.regions.push_back(std::move(regions[r].first));
  }
  out.score = out.tested == 0
                  ? 1.0
                  : 1.0 - static_cast<double>(in_regions) / static_cast<double>(out.tested);
  return out;
}

}  // namespace slam2d
