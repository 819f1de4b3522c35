// SPDX-License-Identifier: MIT
#include "slam2d/sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam2d/core/error.h"

namespace slam2d::sim {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Liang-Barsky: does segment [a, b] touch the box [lo, hi]?
bool SegmentTouchesBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

RayCaster::RayCaster(const World& world, double cell_size)
    : segments_(world.Segments()), circles_(world.pillars) {
  if (!(cell_size > 0.0)) throw Error("RayCaster: cell size must be positive");
  cell_ = cell_size;
  auto [lo, hi] = world.Bounds();
  const double pad = 1e-6 + cell_;
  origin_ = lo - Eigen::Vector2d::Constant(pad);
  nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - origin_.x() + pad) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - origin_.y() + pad) / cell_)));
  if (static_cast<double>(nx_) * ny_ > 5e7)
    throw Error("RayCaster: world too large for the grid cell size");
  circle_base_ = static_cast<std::uint32_t>(segments_.size());

  // Two passes (count, then fill) into one flat array: compact and cache friendly.
  const std::size_t cells = static_cast<std::size_t>(nx_) * ny_;
  std::vector<std::vector<std::uint32_t>> lists(cells);
  auto cell_range = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, int& i0, int& j0,
                        int& i1, int& j1) {
    i0 = std::clamp(static_cast<int>(std::floor((std::min(a.x(), b.x()) - origin_.x()) / cell_)), 0,
                    nx_ - 1);
    i1 = std::clamp(static_cast<int>(std::floor((std::max(a.x(), b.x()) - origin_.x()) / cell_)), 0,
                    nx_ - 1);
    j0 = std::clamp(static_cast<int>(std::floor((std::min(a.y(), b.y()) - origin_.y()) / cell_)), 0,
                    ny_ - 1);
    j1 = std::clamp(static_cast<int>(std::floor((std::max(a.y(), b.y()) - origin_.y()) / cell_)), 0,
                    ny_ - 1);
  };
  const Eigen::Vector2d eps = Eigen::Vector2d::Constant(1e-9);
  for (std::uint32_t s = 0; s < segments_.size(); ++s) {
    int i0, j0, i1, j1;
    cell_range(segments_[s].a, segments_[s].b, i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d clo = origin_ + cell_ * Eigen::Vector2d(i, j);
        if (SegmentTouchesBox(segments_[s].a, segments_[s].b, clo - eps,
                              clo + Eigen::Vector2d::Constant(cell_) + eps)) {
          lists[static_cast<std::size_t>(j) * nx_ + i].push_back(s);
        }
      }
    }
  }
  for (std::uint32_t c = 0; c < circles_.size(); ++c) {
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(circles_[c].radius);
    int i0, j0, i1, j1;
    cell_range(circles_[c].center - r, circles_[c].center + r, i0, j0, i1, j1);
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i)
        lists[static_cast<std::size_t>(j) * nx_ + i].push_back(circle_base_ + c);
    }
  }
  start_.resize(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c)
    start_[c + 1] = start_[c] + static_cast<std::uint32_t>(lists[c].size());
  items_.reserve(start_.back());
  for (const auto& l : lists) items_.insert(items_.end(), l.begin(), l.end());
}

double RayCaster::HitSegment(std::uint32_t i, const Eigen::Vector2d& o,
                             const Eigen::Vector2d& d) const {
  // o + t d = a + s (b - a): t = cross(a - o, e) / cross(d, e), s = cross(a - o, d) / cross(d, e).
  const Eigen::Vector2d& a = segments_[i].a;
  const Eigen::Vector2d e = segments_[i].b - a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-15 * e.norm()) return kInf;  // parallel: a grazing beam sees nothing
  const Eigen::Vector2d ao = a - o;
  const double t = (ao.x() * e.y() - ao.y() * e.x()) / denom;
  const double s = (ao.x() * d.y() - ao.y() * d.x()) / denom;
  if (t < 0.0 || s < -1e-12 || s > 1.0 + 1e-12) return kInf;
  return t;
}

double RayCaster::HitCircle(std::uint32_t i, const Eigen::Vector2d& o,
                            const Eigen::Vector2d& d) const {
  const Circle& c = circles_[i];
  const Eigen::Vector2d oc = o - c.center;
  const double b = oc.dot(d);
  const double cc = oc.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - cc;
  if (disc < 0.0) return kInf;
  const double sq = std::sqrt(disc);
  const double t0 = -b - sq;
  if (t0 >= 0.0) return t0;
  const double t1 = -b + sq;  // origin inside the pillar: the exit point
  return t1 >= 0.0 ? t1 : kInf;
}

double RayCaster::Cast(const Eigen::Vector2d& origin, double angle, double max_range) const {
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d g = (origin - origin_) / cell_;  // grid coordinates
  int i = static_cast<int>(std::floor(g.x()));
  int j = static_cast<int>(std::floor(g.y()));
  const int step_i = d.x() > 0.0 ? 1 : -1;
  const int step_j = d.y() > 0.0 ? 1 : -1;
  // Ray parameter (m) to the next vertical / horizontal cell boundary, and between boundaries.
  const double dt_x = std::abs(d.x()) > 1e-300 ? cell_ / std::abs(d.x()) : kInf;
  const double dt_y = std::abs(d.y()) > 1e-300 ? cell_ / std::abs(d.y()) : kInf;
  double t_x =
      std::abs(d.x()) > 1e-300 ? ((d.x() > 0.0 ? (i + 1 - g.x()) : (g.x() - i)) * dt_x) : kInf;
  double t_y =
      std::abs(d.y()) > 1e-300 ? ((d.y() > 0.0 ? (j + 1 - g.y()) : (g.y() - j)) * dt_y) : kInf;
  double best = kInf;
  double t_enter = 0.0;
  // A ray starting outside the grid only matters if it enters it; the grid is padded by a
  // cell around all walls, so skipping cells outside is exact.
  while (t_enter <= max_range) {
    if (i >= 0 && j >= 0 && i < nx_ && j < ny_) {
      const std::size_t c = static_cast<std::size_t>(j) * nx_ + i;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const std::uint32_t item = items_[k];
        const double t = item < circle_base_ ? HitSegment(item, origin, d)
                                             : HitCircle(item - circle_base_, origin, d);
        best = std::min(best, t);
      }
    } else if ((i < 0 && step_i < 0) || (j < 0 && step_j < 0) || (i >= nx_ && step_i > 0) ||
               (j >= ny_ && step_j > 0)) {
      break;  // leaving the grid for good
    }
    const double t_exit = std::min(t_x, t_y);
    if (best <= t_exit) break;
    t_enter = t_exit;
    if (t_x < t_y) {
      t_x += dt_x;
      i += step_i;
    } else {
      t_y += dt_y;
      j += step_j;
    }
  }
  return best < max_range ? best : max_range;
}

}  // namespace slam2d::sim
