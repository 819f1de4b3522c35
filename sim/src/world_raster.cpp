// SPDX-License-Identifier: MIT
#include "slam2d/sim/world_raster.h"

#include <cmath>
#include <vector>

#include "slam2d/core/error.h"

namespace slam2d::sim {

MapImage RasterizeWorld(const World& world, const RasterOptions& o) {
  if (!(o.resolution > 0.0) || o.margin < 0.0)
    throw Error("raster: resolution must be positive, margin >= 0");
  const auto [lo, hi] = world.Bounds();
  MapImage map;
  map.resolution = o.resolution;
  // Snap the origin to a multiple of the resolution so cell borders are round numbers.
  map.origin =
      ((lo - Eigen::Vector2d::Constant(o.margin)) / o.resolution).array().floor() * o.resolution;
  map.width = static_cast<int>(std::ceil((hi.x() + o.margin - map.origin.x()) / o.resolution));
  map.height = static_cast<int>(std::ceil((hi.y() + o.margin - map.origin.y()) / o.resolution));
  if (static_cast<double>(map.width) * map.height > 2e8) throw Error("raster: map too large");
  map.cells.assign(static_cast<std::size_t>(map.width) * map.height, -1);
  auto set = [&](int c, int r) {
    if (c >= 0 && r >= 0 && c < map.width && r < map.height) {
      map.cells[static_cast<std::size_t>(r) * map.width + c] = 100;
    }
  };
  // Marks the cell of p; where the trace steps diagonally, also a side cell (4-connected).
  int prev_c = 0, prev_r = 0;
  bool have_prev = false;
  auto mark = [&](const Eigen::Vector2d& p) {
    const int c = static_cast<int>(std::floor((p.x() - map.origin.x()) / o.resolution));
    const int r = static_cast<int>(std::floor((p.y() - map.origin.y()) / o.resolution));
    set(c, r);
    if (have_prev && c != prev_c && r != prev_r) set(prev_c, r);
    prev_c = c;
    prev_r = r;
    have_prev = true;
  };
  const double step = o.resolution / 8.0;
  for (const Segment& s : world.Segments()) {
    const double len = (s.b - s.a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    have_prev = false;
    for (int i = 0; i <= n; ++i) mark(s.a + (s.b - s.a) * (static_cast<double>(i) / n));
  }
  for (const Circle& c : world.pillars) {
    const int n =
        std::max(8, static_cast<int>(std::ceil(2.0 * 3.14159265358979323846 * c.radius / step)));
    for (int i = 0; i <= n; ++i) {
      const double a = 2.0 * 3.14159265358979323846 * i / n;
      if (i == 0) have_prev = false;
      mark(c.center + c.radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  // Flood fill the free space from the start cell.
  const int c0 = static_cast<int>(std::floor((world.start.x() - map.origin.x()) / o.resolution));
  const int r0 = static_cast<int>(std::floor((world.start.y() - map.origin.y()) / o.resolution));
  if (c0 < 0 || r0 < 0 || c0 >= map.width || r0 >= map.height) return map;
  std::vector<int> stack{r0 * map.width + c0};
  if (map.cells[static_cast<std::size_t>(stack[0])] != -1) return map;
  map.cells[static_cast<std::size_t>(stack[0])] = 0;
  while (!stack.empty()) {
    const int idx = stack.back();
    stack.pop_back();
    const int r = idx / map.width, c = idx % map.width;
    const int nb[4][2] = {{c + 1, r}, {c - 1, r}, {c, r + 1}, {c, r - 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= map.width || q[1] >= map.height) continue;
      const int j = q[1] * map.width + q[0];
      if (map.cells[static_cast<std::size_t>(j)] == -1) {
        map.cells[static_cast<std::size_t>(j)] = 0;
        stack.push_back(j);
      }
    }
  }
  return map;
}

}  // namespace slam2d::sim
