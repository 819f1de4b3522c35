// SPDX-License-Identifier: MIT
#include "manhattan_world.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace slam2d::bench {
namespace {

constexpr double kQuarter = 1.5707963267948966;
const int kDx[4] = {1, 0, -1, 0};
const int kDy[4] = {0, 1, 0, -1};

/// The next heading (0..3, quarter turns) at place (x, y): a random turn now and then, and
/// never off the grid.
int NextHeading(int x, int y, int heading, int side, double turn_probability, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = u(rng);
  int h = heading;
  if (r < 0.5 * turn_probability)
    h = (heading + 1) % 4;
  else if (r < turn_probability)
    h = (heading + 3) % 4;
  auto inside = [&](int d) {
    const int nx = x + kDx[d], ny = y + kDy[d];
    return nx >= 0 && ny >= 0 && nx < side && ny < side;
  };
  if (inside(h)) return h;
  const int turns[3] = {(h + 1) % 4, (h + 3) % 4, (h + 2) % 4};
  const int first = u(rng) < 0.5 ? 0 : 1;  // left or right first, at random
  if (inside(turns[first])) return turns[first];
  if (inside(turns[1 - first])) return turns[1 - first];
  return turns[2];
}

}  // namespace

ManhattanGraph MakeManhattanWorld(const ManhattanOptions& o) {
  const int side = o.side > 0 ? o.side
                              : std::max(2, static_cast<int>(std::lround(std::sqrt(
                                                o.poses / std::max(o.visits_per_place, 1.0)))));
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ManhattanGraph out;
  std::vector<std::vector<int>> visits(static_cast<std::size_t>(side) * side);
  int x = side / 2, y = side / 2, heading = 0;
  for (int k = 0; k < o.poses; ++k) {
    if (k > 0) {
      heading = NextHeading(x, y, heading, side, o.turn_probability, rng);
      x += kDx[heading];
      y += kDy[heading];
    }
    out.truth.emplace_back(x - side / 2, y - side / 2, heading * kQuarter);
  }
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  info.diagonal() << 1.0 / (o.sigma_xy * o.sigma_xy), 1.0 / (o.sigma_xy * o.sigma_xy),
      1.0 / (o.sigma_theta * o.sigma_theta);
  auto measure = [&](int i, int j) {
    return out.truth[i].between(out.truth[j]) *
           Pose2(o.sigma_xy * nd(rng), o.sigma_xy * nd(rng), o.sigma_theta * nd(rng));
  };
  Pose2 guess = out.truth[0];
  out.graph.AddNode(NodeId(0), guess);
  for (int k = 0; k < o.poses; ++k) {
    if (k > 0) {
      const Pose2 z = measure(k - 1, k);
      guess = guess * z;
      out.graph.AddNode(NodeId(k), guess);
      out.graph.AddEdge(Edge{NodeId(k - 1), NodeId(k), z, info, EdgeKind::kOdometry});
    }
    const Pose2& t = out.truth[k];
    auto& seen = visits[static_cast<std::size_t>(std::lround(t.y()) + side / 2) * side +
                        static_cast<std::size_t>(std::lround(t.x()) + side / 2)];
    // Revisits only: not the pose just before (a step back to the same place is rare anyway).
    if (!seen.empty() && seen.back() < k - 1 && u(rng) < o.closure_probability) {
      const int recent = std::min<int>(o.max_recent_visits, static_cast<int>(seen.size()));
      const int pick = seen[seen.size() - 1 - static_cast<std::size_t>(rng() % recent)];
      out.graph.AddEdge(
          Edge{NodeId(pick), NodeId(k), measure(pick, k), info, EdgeKind::kLoopClosure});
    }
    seen.push_back(k);
  }
  return out;
}

}  // namespace slam2d::bench
