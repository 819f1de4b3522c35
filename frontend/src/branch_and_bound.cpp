// SPDX-License-Identifier: MIT
// The bound of a candidate placement at a level of the grid and the depth-first branch and
// bound that refines the best candidates down to level 0 (Hess et al. 2016, Sec. V).
#include <algorithm>
#include <array>
#include <cmath>

#include "correlative_search.h"

namespace slam2d::detail {
namespace {

std::ptrdiff_t Offset(const PaddedLevels& padded, int x, int y) {
  return static_cast<std::ptrdiff_t>(y) * padded.width + x;
}

/// Best first, ties in generation order (a stable insertion sort: what std::sort does on so
/// few elements).
void SortBestFirst(std::array<Candidate, 4>& children, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    const Candidate v = children[i];
    std::size_t j = i;
    for (; j > 0 && v.score > children[j - 1].score; --j) children[j] = children[j - 1];
    children[j] = v;
  }
}

}  // namespace

double PlacementScorer::Score(int h, const Candidate& c) {
  ++evaluated;
  const RotatedScan& scan = scans[static_cast<std::size_t>(c.angle)];
  const std::uint8_t* level = padded.levels[static_cast<std::size_t>(h)];
  const std::ptrdiff_t base = Offset(padded, c.x, c.y);
  unsigned sum = 0;
  for (const std::ptrdiff_t i : scan.inside) sum += level[i + base];
  for (const Eigen::Vector2i& cell : scan.border) sum += grid.At(h, cell.x() + c.x, cell.y() + c.y);
  return sum / norm;
}

void PlacementScorer::ScoreChildren(int h, const Candidate& c, int half, unsigned sums[4]) const {
  const RotatedScan& scan = scans[static_cast<std::size_t>(c.angle)];
  const std::uint8_t* level = padded.levels[static_cast<std::size_t>(h)];
  const std::ptrdiff_t base = Offset(padded, c.x, c.y), dx = half, dy = Offset(padded, 0, half),
                       dxy = dx + dy;
  unsigned s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (const std::ptrdiff_t i : scan.inside) {
    const std::uint8_t* q = level + (i + base);
    s0 += q[0];
    s1 += q[dx];
    s2 += q[dy];
    s3 += q[dxy];
  }
  for (const Eigen::Vector2i& cell : scan.border) {
    const int x = cell.x() + c.x, y = cell.y() + c.y;
    s0 += grid.At(h, x, y);
    s1 += grid.At(h, x + half, y);
    s2 += grid.At(h, x, y + half);
    s3 += grid.At(h, x + half, y + half);
  }
  sums[0] = s0;
  sums[1] = s1;
  sums[2] = s2;
  sums[3] = s3;
}

std::vector<Candidate> TopCandidates(PlacementScorer& scorer, const SearchLattice& lattice) {
  std::vector<Candidate> candidates;
  for (int a = 0; a < static_cast<int>(scorer.scans.size()); ++a) {
    for (int y = -lattice.window; y <= lattice.window; y += lattice.stride) {
      for (int x = -lattice.window; x <= lattice.window; x += lattice.stride) {
        Candidate c{a, x, y, 0.0};
        c.score = scorer.Score(lattice.top, c);
        candidates.push_back(c);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return candidates;
}

bool BranchAndBound::Excluded(const Candidate& c, int h) const {
  if (exclude_radius < 0.0) return false;
  const int extent = (1 << h) - 1;
  const double dx = std::max(std::abs(c.x - exclude_x), std::abs(c.x + extent - exclude_x));
  const double dy = std::max(std::abs(c.y - exclude_y), std::abs(c.y + extent - exclude_y));
  return dx * dx + dy * dy <= exclude_radius * exclude_radius;
}

Candidate BranchAndBound::Branch(const Candidate* first, const Candidate* last, int h,
                                 Candidate best) {
  for (const Candidate* it = first; it != last; ++it) {
    const Candidate& c = *it;
    if (c.score <= best.score) break;  // sorted: no later candidate can win either
    if (Excluded(c, h)) continue;
    if (h == 0) return c;  // exact score, the best of a sorted list
    const int half = 1 << (h - 1);
    unsigned sums[4];
    scorer.ScoreChildren(h - 1, c, half, sums);
    std::array<Candidate, 4> children;
    std::size_t n = 0;
    for (int k = 0; k < 4; ++k) {
      Candidate child{c.angle, c.x + (k & 1) * half, c.y + (k >> 1) * half, 0.0};
      if (child.x > window || child.y > window) continue;
      ++scorer.evaluated;
      child.score = sums[k] / scorer.norm;
      children[n++] = child;
    }
    SortBestFirst(children, n);
    best = Branch(children.data(), children.data() + n, h - 1, best);
  }
  return best;
}

}  // namespace slam2d::detail
