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

std::vector<Candidate> SortedBestFirst(std::vector<Candidate> candidates) {
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  return candidates;
}

/// TopCandidates splits the top level by column phase when the placements read at least this
/// many times its number of cells.
constexpr std::size_t kPhaseSplitReadsPerCell = 8;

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
  // The top level's placements step by `stride` cells, so a point's reads for consecutive x
  // offsets lie `stride` bytes apart. Split by column phase (column mod stride), the level's
  // rows hold them contiguously: every point then adds one run of bytes per y offset to the
  // sums of a whole row of placements. Reads beyond the padded level are zeros, as
  // LikelihoodGrid::At's beyond the grid: each run is clipped to the level, so the points
  // outside the margins (RotatedScan::border) need no checks either. The sums are the
  // integers PlacementScorer::Score adds.
  const int stride = lattice.stride, top = lattice.top;
  std::vector<int> offsets;
  for (int v = -lattice.window; v <= lattice.window; v += stride) offsets.push_back(v);
  const auto nx = static_cast<std::ptrdiff_t>(offsets.size());
  const PaddedLevels& padded = scorer.padded;
  const std::ptrdiff_t width = padded.width;
  const std::ptrdiff_t rows = scorer.grid.height + padded.pad_y + padded.pad_y_hi;
  const std::uint8_t* level = padded.levels[static_cast<std::size_t>(top)];
  std::vector<Candidate> candidates;
  candidates.reserve(scorer.scans.size() * offsets.size() * offsets.size());
  // Splitting the level costs a pass over it: with few placements per point (narrow windows)
  // and no border points, scoring each placement as the finer levels do costs less.
  std::size_t reads = 0, border = 0;
  for (const RotatedScan& scan : scorer.scans) {
    reads += (scan.inside.size() + scan.border.size()) * offsets.size() * offsets.size();
    border += scan.border.size();
  }
  if (border == 0 && reads < kPhaseSplitReadsPerCell * static_cast<std::size_t>(rows * width)) {
    for (int a = 0; a < static_cast<int>(scorer.scans.size()); ++a) {
      for (const int y : offsets) {
        for (const int x : offsets) {
          Candidate c{a, x, y, 0.0};
          c.score = scorer.Score(top, c);
          candidates.push_back(c);
        }
      }
    }
    return SortedBestFirst(std::move(candidates));
  }
  std::vector<std::vector<std::uint8_t>> phases(static_cast<std::size_t>(stride));
  std::vector<std::ptrdiff_t> phase_width(static_cast<std::size_t>(stride));
  for (int ph = 0; ph < stride; ++ph) {
    const std::ptrdiff_t cols = ph < width ? (width - ph + stride - 1) / stride : 0;
    phase_width[ph] = cols;
    std::vector<std::uint8_t>& out = phases[ph];
    out.resize(static_cast<std::size_t>(cols * rows));
    for (std::ptrdiff_t r = 0; r < rows; ++r) {
      const std::uint8_t* row = level + r * width + ph;
      std::uint8_t* dst = out.data() + r * cols;
      for (std::ptrdiff_t c = 0; c < cols; ++c) dst[c] = row[c * stride];
    }
  }
  const auto floor_div = [](std::ptrdiff_t a, std::ptrdiff_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  };
  std::vector<unsigned> sums(static_cast<std::size_t>(nx * nx));
  // Adds the point at padded (row0, col0) to every placement's sum.
  const auto add_point = [&](std::ptrdiff_t row0, std::ptrdiff_t col0) {
    const std::ptrdiff_t first_col = col0 - lattice.window;  // the read at offset index 0
    const std::ptrdiff_t k_lo = std::max<std::ptrdiff_t>(0, -floor_div(first_col, stride));
    const std::ptrdiff_t k_hi = std::min(nx - 1, floor_div(width - 1 - first_col, stride));
    if (k_lo > k_hi) return;
    const std::ptrdiff_t col = first_col + k_lo * stride;  // >= 0
    const std::ptrdiff_t ph = col % stride, cols = phase_width[ph], n = k_hi - k_lo + 1;
    for (std::ptrdiff_t j = 0; j < nx; ++j) {
      const std::ptrdiff_t r = row0 + offsets[j];
      if (r < 0 || r >= rows) continue;
      const std::uint8_t* src = phases[ph].data() + r * cols + col / stride;
      unsigned* dst = sums.data() + j * nx + k_lo;
      for (std::ptrdiff_t k = 0; k < n; ++k) dst[k] += src[k];
    }
  };
  for (int a = 0; a < static_cast<int>(scorer.scans.size()); ++a) {
    const RotatedScan& scan = scorer.scans[static_cast<std::size_t>(a)];
    std::fill(sums.begin(), sums.end(), 0u);
    for (const std::ptrdiff_t i : scan.inside) add_point(i / width, i % width);
    for (const Eigen::Vector2i& cell : scan.border) {
      add_point(cell.y() + padded.pad_y, cell.x() + padded.pad_x);
    }
    for (std::ptrdiff_t j = 0; j < nx; ++j) {
      for (std::ptrdiff_t k = 0; k < nx; ++k) {
        candidates.push_back({a, offsets[k], offsets[j], sums[j * nx + k] / scorer.norm});
      }
    }
  }
  scorer.evaluated += candidates.size();
  return SortedBestFirst(std::move(candidates));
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
