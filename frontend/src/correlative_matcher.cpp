// SPDX-License-Identifier: MIT
#include "slam2d/frontend/correlative_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "slam2d/core/error.h"

namespace slam2d {

LikelihoodGrid BuildLikelihoodGrid(const PointCloud2& target, const LikelihoodGridOptions& o) {
  if (!(o.resolution > 0.0) || !(o.sigma > 0.0) || !(o.cutoff_sigmas > 0.0) || o.levels < 1 ||
      o.levels > 12 || !std::isfinite(o.resolution) || !std::isfinite(o.sigma)) {
    throw Error("BuildLikelihoodGrid: invalid options");
  }
  LikelihoodGrid grid;
  grid.resolution = o.resolution;
  grid.sigma = o.sigma;
  if (target.empty()) return grid;
  Eigen::Vector2d lo = target.front(), hi = target.front();
  for (const Eigen::Vector2d& p : target) {
    if (!p.allFinite()) throw Error("BuildLikelihoodGrid: non-finite target point");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if ((hi - lo).maxCoeff() > o.max_extent)
    throw Error("BuildLikelihoodGrid: target extent exceeds max_extent");
  const double cutoff = o.cutoff_sigmas * o.sigma;
  const int radius = static_cast<int>(std::ceil(cutoff / o.resolution));
  // Low-side padding of 2^(levels-1) empty cells: a coarse window that starts left of the grid
  // then covers only empty cells, so At() returning 0 outside stays an upper bound.
  const int pad = (1 << (o.levels - 1)) + radius;
  grid.origin = lo - Eigen::Vector2d::Constant(pad * o.resolution);
  grid.width = static_cast<int>(std::ceil((hi.x() - grid.origin.x()) / o.resolution)) + radius + 1;
  grid.height = static_cast<int>(std::ceil((hi.y() - grid.origin.y()) / o.resolution)) + radius + 1;
  const auto cells = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);

  std::vector<std::uint8_t> fine(cells, 0);
  const double inv_two_sigma_sq = 1.0 / (2.0 * o.sigma * o.sigma);
  const double cutoff_sq = cutoff * cutoff;
  for (const Eigen::Vector2d& p : target) {
    const int cx = static_cast<int>(std::floor((p.x() - grid.origin.x()) / o.resolution));
    const int cy = static_cast<int>(std::floor((p.y() - grid.origin.y()) / o.resolution));
    for (int y = std::max(0, cy - radius); y <= std::min(grid.height - 1, cy + radius); ++y) {
      const double dy = grid.origin.y() + (y + 0.5) * o.resolution - p.y();
      for (int x = std::max(0, cx - radius); x <= std::min(grid.width - 1, cx + radius); ++x) {
        const double dx = grid.origin.x() + (x + 0.5) * o.resolution - p.x();
        const double d_sq = dx * dx + dy * dy;
        if (d_sq > cutoff_sq) continue;
        const auto v =
            static_cast<std::uint8_t>(std::lround(255.0 * std::exp(-d_sq * inv_two_sigma_sq)));
        std::uint8_t& cell =
            fine[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width) +
                 static_cast<std::size_t>(x)];
        cell = std::max(cell, v);
      }
    }
  }
  grid.levels.push_back(std::move(fine));
  for (int h = 1; h < o.levels; ++h) {
    const int s = 1 << (h - 1);
    const std::vector<std::uint8_t>& prev = grid.levels.back();
    std::vector<std::uint8_t> next(cells, 0);
    const auto at = [&](int x, int y) -> std::uint8_t {
      if (x >= grid.width || y >= grid.height) return 0;
      return prev[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width) +
                  static_cast<std::size_t>(x)];
    };
    for (int y = 0; y < grid.height; ++y) {
      for (int x = 0; x < grid.width; ++x) {
        next[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width) +
             static_cast<std::size_t>(x)] =
            std::max({at(x, y), at(x + s, y), at(x, y + s), at(x + s, y + s)});
      }
    }
    grid.levels.push_back(std::move(next));
  }
  return grid;
}

namespace {

struct Candidate {
  int angle = 0;     // index into the rotated scans
  int x = 0, y = 0;  // offset in cells
  double score = 0.0;
};

struct Search {
  const LikelihoodGrid& grid;
  const std::vector<std::vector<Eigen::Vector2i>>& scans;  // per angle, cells of the source points
  int window = 0;                                          // cells
  std::size_t evaluated = 0;

  double Score(int h, const Candidate& c) {
    ++evaluated;
    unsigned sum = 0;
    for (const Eigen::Vector2i& cell : scans[static_cast<std::size_t>(c.angle)])
      sum += grid.At(h, cell.x() + c.x, cell.y() + c.y);
    return sum / (255.0 * static_cast<double>(scans[static_cast<std::size_t>(c.angle)].size()));
  }

  /// Depth-first branch and bound; `candidates` are scored at level h and sorted best first.
  Candidate Branch(const std::vector<Candidate>& candidates, int h, Candidate best) {
    for (const Candidate& c : candidates) {
      if (c.score <= best.score) break;  // sorted: no later candidate can win either
      if (h == 0) return c;              // exact score, the best of a sorted list
      const int half = 1 << (h - 1);
      std::vector<Candidate> children;
      children.reserve(4);
      for (int dy : {0, half}) {
        for (int dx : {0, half}) {
          Candidate child{c.angle, c.x + dx, c.y + dy, 0.0};
          if (child.x > window || child.y > window) continue;
          child.score = Score(h - 1, child);
          children.push_back(child);
        }
      }
      std::sort(children.begin(), children.end(),
                [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
      best = Branch(children, h - 1, best);
    }
    return best;
  }
};

CorrelativeResult Fail(std::string message, const Pose2& guess) {
  CorrelativeResult r;
  r.message = std::move(message);
  r.T_target_source = guess;
  return r;
}

}  // namespace

CorrelativeResult MatchCorrelative(const PointCloud2& source, const LikelihoodGrid& grid,
                                   const Pose2& guess, const CorrelativeOptions& o) {
  if (!guess.vector().allFinite()) return Fail("initial guess is not finite", guess);
  if (grid.empty()) return Fail("empty target grid", guess);
  if (source.empty()) return Fail("empty source", guess);
  if (!(o.linear_window >= 0.0) || !(o.angular_window >= 0.0) || !(o.angular_step >= 0.0) ||
      o.linear_window > 1000.0 || o.angular_window > 4.0) {
    return Fail("invalid correlative options", guess);
  }
  double max_range = 0.0;
  for (const Eigen::Vector2d& p : source) {
    if (!p.allFinite()) return Fail("source has a non-finite point", guess);
    max_range = std::max(max_range, p.norm());
  }
  const double res = grid.resolution;
  double step = o.angular_step;
  if (step <= 0.0) {
    step = max_range > res ? std::acos(1.0 - res * res / (2.0 * max_range * max_range))
                           : o.angular_window + 1.0;
  }
  const int n_angles =
      o.angular_window > 0.0 ? static_cast<int>(std::ceil(o.angular_window / step)) : 0;

  // The source discretised once per heading; translations then shift integer cells.
  std::vector<std::vector<Eigen::Vector2i>> scans;
  std::vector<double> headings;
  scans.reserve(static_cast<std::size_t>(2 * n_angles + 1));
  for (int k = -n_angles; k <= n_angles; ++k) {
    const double theta = guess.theta() + k * step;
    const Pose2 T(guess.translation(), theta);
    std::vector<Eigen::Vector2i> cells;
    cells.reserve(source.size());
    for (const Eigen::Vector2d& p : source) {
      const Eigen::Vector2d q = (T * p - grid.origin) / res;
      cells.emplace_back(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
    }
    scans.push_back(std::move(cells));
    headings.push_back(theta);
  }

  Search search{grid, scans, static_cast<int>(std::ceil(o.linear_window / res)), 0};
  const int top = static_cast<int>(grid.levels.size()) - 1;
  const int stride = 1 << top;
  std::vector<Candidate> candidates;
  for (int a = 0; a < static_cast<int>(scans.size()); ++a) {
    for (int y = -search.window; y <= search.window; y += stride) {
      for (int x = -search.window; x <= search.window; x += stride) {
        Candidate c{a, x, y, 0.0};
        c.score = search.Score(top, c);
        candidates.push_back(c);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  Candidate none;
  none.score = o.min_score;
  none.angle = -1;
  const Candidate best = search.Branch(candidates, top, none);

  CorrelativeResult r;
  r.evaluated = search.evaluated;
  if (best.angle < 0) {
    r.message = "no placement scored above min_score " + std::to_string(o.min_score);
    r.T_target_source = guess;
    return r;
  }
  r.found = true;
  r.score = best.score;
  r.T_target_source = Pose2(guess.x() + best.x * res, guess.y() + best.y * res,
                            headings[static_cast<std::size_t>(best.angle)]);
  const double hit_value =
      255.0 * std::exp(-o.hit_distance * o.hit_distance / (2.0 * grid.sigma * grid.sigma));
  std::size_t hits = 0;
  for (const Eigen::Vector2i& cell : scans[static_cast<std::size_t>(best.angle)]) {
    if (grid.At(0, cell.x() + best.x, cell.y() + best.y) >= hit_value) ++hits;
  }
  r.hit_fraction = static_cast<double>(hits) / static_cast<double>(source.size());
  return r;
}

}  // namespace slam2d
