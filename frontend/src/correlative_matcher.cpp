// SPDX-License-Identifier: MIT
#include "slam2d/frontend/correlative_matcher.h"

#include <algorithm>
#include <array>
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

  // The fine level: each cell takes the value of its nearest point within the cutoff. The
  // value falls with the distance, so the largest of the points' values is the value of the
  // smallest squared distance: keep that per cell, then take one exp per reached cell.
  const double inv_two_sigma_sq = 1.0 / (2.0 * o.sigma * o.sigma);
  const double cutoff_sq = cutoff * cutoff;
  const auto w = static_cast<std::size_t>(grid.width);
  std::vector<double> nearest_sq(cells, std::numeric_limits<double>::infinity());
  std::vector<double> dx_sq(static_cast<std::size_t>(2 * radius + 1));
  for (const Eigen::Vector2d& p : target) {
    const int cx = static_cast<int>(std::floor((p.x() - grid.origin.x()) / o.resolution));
    const int cy = static_cast<int>(std::floor((p.y() - grid.origin.y()) / o.resolution));
    const int x0 = std::max(0, cx - radius), x1 = std::min(grid.width - 1, cx + radius);
    const int y0 = std::max(0, cy - radius), y1 = std::min(grid.height - 1, cy + radius);
    for (int x = x0; x <= x1; ++x) {
      const double dx = grid.origin.x() + (x + 0.5) * o.resolution - p.x();
      dx_sq[static_cast<std::size_t>(x - x0)] = dx * dx;
    }
    for (int y = y0; y <= y1; ++y) {
      const double dy = grid.origin.y() + (y + 0.5) * o.resolution - p.y();
      const double dy_sq = dy * dy;
      double* row =
          nearest_sq.data() + static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x0);
      for (int i = 0; i <= x1 - x0; ++i)
        row[i] = std::min(row[i], dx_sq[static_cast<std::size_t>(i)] + dy_sq);
    }
  }
  std::vector<std::uint8_t> fine(cells, 0);
  for (std::size_t i = 0; i < cells; ++i) {
    const double d_sq = nearest_sq[i];
    if (d_sq <= cutoff_sq)
      fine[i] = static_cast<std::uint8_t>(std::lround(255.0 * std::exp(-d_sq * inv_two_sigma_sq)));
  }
  grid.levels.push_back(std::move(fine));
  // Level h: the maximum over the 2^h x 2^h fine cells from (x, y) = the maximum of level
  // h-1 at (x, y), (x+s, y), (x, y+s), (x+s, y+s) with s = 2^(h-1), cells beyond the grid 0;
  // taken as a maximum along the rows, then along the columns.
  std::vector<std::uint8_t> rows(cells);
  for (int h = 1; h < o.levels; ++h) {
    const auto s = static_cast<std::size_t>(1) << (h - 1);
    const std::vector<std::uint8_t>& prev = grid.levels.back();
    for (std::size_t y = 0; y < static_cast<std::size_t>(grid.height); ++y) {
      const std::uint8_t* in = prev.data() + y * w;
      std::uint8_t* out = rows.data() + y * w;
      const std::size_t split = w > s ? w - s : 0;
      for (std::size_t x = 0; x < split; ++x) out[x] = std::max(in[x], in[x + s]);
      for (std::size_t x = split; x < w; ++x) out[x] = in[x];
    }
    std::vector<std::uint8_t> next(cells);
    const auto height = static_cast<std::size_t>(grid.height);
    const std::size_t split = height > s ? height - s : 0;
    for (std::size_t y = 0; y < split; ++y) {
      const std::uint8_t* a = rows.data() + y * w;
      const std::uint8_t* b = a + s * w;
      std::uint8_t* out = next.data() + y * w;
      for (std::size_t x = 0; x < w; ++x) out[x] = std::max(a[x], b[x]);
    }
    std::copy(rows.begin() + static_cast<std::ptrdiff_t>(split * w), rows.end(),
              next.begin() + static_cast<std::ptrdiff_t>(split * w));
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

/// The grid's levels with zero margins, so that the scoring loops read most points without
/// bounds checks. Cell (x, y) of the grid is (x + pad_x, y + pad_y) here. Without margins
/// the grid's own levels are used.
struct PaddedLevels {
  std::vector<std::vector<std::uint8_t>> storage;
  std::vector<const std::uint8_t*> levels;
  int width = 0, pad_x = 0, pad_y = 0;
};

/// The source at one heading: the grid cell of every point; then, of the points the search can
/// see (the others are outside the grid at every offset: they score 0), the padded linear
/// indices of those whose every read lies in the margins (`inside`), and the cells of the
/// rest (`border`, read with bounds checks; none unless the window exceeds the margins' cap).
struct RotatedScan {
  std::vector<Eigen::Vector2i> cells;
  std::vector<std::ptrdiff_t> inside;
  std::vector<Eigen::Vector2i> border;
};

struct Search {
  const LikelihoodGrid& grid;
  const PaddedLevels& padded;
  const std::vector<RotatedScan>& scans;
  int window = 0;     // cells
  double norm = 1.0;  // 255 * number of source points
  std::size_t evaluated = 0;
  // Offsets within `exclude_radius` cells of (exclude_x, exclude_y) are skipped (< 0: none).
  double exclude_radius = -1.0;
  int exclude_x = 0, exclude_y = 0;

  /// Every offset a level-h candidate covers ([x, x + 2^h) x [y, y + 2^h)) is excluded: its
  /// farthest corner lies within the disc.
  bool Excluded(const Candidate& c, int h) const {
    if (exclude_radius < 0.0) return false;
    const int extent = (1 << h) - 1;
    const double dx = std::max(std::abs(c.x - exclude_x), std::abs(c.x + extent - exclude_x));
    const double dy = std::max(std::abs(c.y - exclude_y), std::abs(c.y + extent - exclude_y));
    return dx * dx + dy * dy <= exclude_radius * exclude_radius;
  }

  std::ptrdiff_t Offset(int x, int y) const {
    return static_cast<std::ptrdiff_t>(y) * padded.width + x;
  }

  double Score(int h, const Candidate& c) {
    ++evaluated;
    const RotatedScan& scan = scans[static_cast<std::size_t>(c.angle)];
    const std::uint8_t* level = padded.levels[static_cast<std::size_t>(h)];
    const std::ptrdiff_t base = Offset(c.x, c.y);
    unsigned sum = 0;
    for (const std::ptrdiff_t i : scan.inside) sum += level[i + base];
    for (const Eigen::Vector2i& cell : scan.border)
      sum += grid.At(h, cell.x() + c.x, cell.y() + c.y);
    return sum / norm;
  }

  /// The four children of `c` (offsets {0, half} x {0, half}, x first) scored at level h in
  /// one pass over the points; sums[k] is the k-th child's.
  void ScoreChildren(int h, const Candidate& c, int half, unsigned sums[4]) const {
    const RotatedScan& scan = scans[static_cast<std::size_t>(c.angle)];
    const std::uint8_t* level = padded.levels[static_cast<std::size_t>(h)];
    const std::ptrdiff_t base = Offset(c.x, c.y), dx = half, dy = Offset(0, half), dxy = dx + dy;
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

  /// Depth-first branch and bound; `candidates` are scored at level h and sorted best first.
  Candidate Branch(const Candidate* first, const Candidate* last, int h, Candidate best) {
    for (const Candidate* it = first; it != last; ++it) {
      const Candidate& c = *it;
      if (c.score <= best.score) break;  // sorted: no later candidate can win either
      if (Excluded(c, h)) continue;
      if (h == 0) return c;              // exact score, the best of a sorted list
      const int half = 1 << (h - 1);
      unsigned sums[4];
      ScoreChildren(h - 1, c, half, sums);
      std::array<Candidate, 4> children;
      std::size_t n = 0;
      for (int k = 0; k < 4; ++k) {
        Candidate child{c.angle, c.x + (k & 1) * half, c.y + (k >> 1) * half, 0.0};
        if (child.x > window || child.y > window) continue;
        ++evaluated;
        child.score = sums[k] / norm;
        children[n++] = child;
      }
      // Best first, ties in generation order (a stable insertion sort: what std::sort does
      // on so few elements).
      for (std::size_t i = 1; i < n; ++i) {
        const Candidate v = children[i];
        std::size_t j = i;
        for (; j > 0 && v.score > children[j - 1].score; --j) children[j] = children[j - 1];
        children[j] = v;
      }
      best = Branch(children.data(), children.data() + n, h - 1, best);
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

/// floor(v) as an int, far values clamped (they lie outside any grid either way).
int CellOf(double v) { return static_cast<int>(std::floor(std::clamp(v, -1e9, 1e9))); }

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
  const int window = static_cast<int>(std::ceil(o.linear_window / res));
  const int top = static_cast<int>(grid.levels.size()) - 1;
  const int stride = 1 << top;
  // Offsets searched: [-window, window] on each axis; ScoreChildren also reads up to half a
  // stride beyond (children it then drops): a point at cell v reads [v - lo, v + hi].
  const int lo = window, hi = window + stride;

  // The source discretised once per heading; translations then shift integer cells.
  std::vector<RotatedScan> scans;
  std::vector<double> headings;
  scans.reserve(static_cast<std::size_t>(2 * n_angles + 1));
  const auto visible = [&](const Eigen::Vector2i& v) {
    return static_cast<long long>(v.x()) + hi >= 0 && v.x() - lo < grid.width &&
           static_cast<long long>(v.y()) + hi >= 0 && v.y() - lo < grid.height;
  };
  Eigen::Vector2i cell_min = Eigen::Vector2i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector2i cell_max = Eigen::Vector2i::Constant(std::numeric_limits<int>::min());
  for (int k = -n_angles; k <= n_angles; ++k) {
    const double theta = guess.theta() + k * step;
    const Pose2 T(guess.translation(), theta);
    // T * p with the rotation's cos and sin taken once (same arithmetic as Pose2::operator*).
    const double cos_t = std::cos(T.theta()), sin_t = std::sin(T.theta());
    RotatedScan scan;
    scan.cells.reserve(source.size());
    for (const Eigen::Vector2d& p : source) {
      const double qx = T.x() + cos_t * p.x() - sin_t * p.y();
      const double qy = T.y() + sin_t * p.x() + cos_t * p.y();
      const Eigen::Vector2i cell(CellOf((qx - grid.origin.x()) / res),
                                 CellOf((qy - grid.origin.y()) / res));
      scan.cells.push_back(cell);
      if (visible(cell)) {
        cell_min = cell_min.cwiseMin(cell);
        cell_max = cell_max.cwiseMax(cell);
      }
    }
    scans.push_back(std::move(scan));
    headings.push_back(theta);
  }

  // Margins so that every visible point's reads stay in the padded levels, each at most
  // kMaxPad cells (bounded memory for huge windows: the points beyond are read with checks).
  constexpr int kMaxPad = 512;
  PaddedLevels padded;
  int pad_x_hi = 0, pad_y_hi = 0;
  if (cell_min.x() <= cell_max.x()) {  // some point is visible
    padded.pad_x = std::clamp(lo - cell_min.x(), 0, kMaxPad);
    padded.pad_y = std::clamp(lo - cell_min.y(), 0, kMaxPad);
    pad_x_hi = std::clamp(cell_max.x() + hi + 1 - grid.width, 0, kMaxPad);
    pad_y_hi = std::clamp(cell_max.y() + hi + 1 - grid.height, 0, kMaxPad);
  }
  padded.width = grid.width + padded.pad_x + pad_x_hi;
  if (padded.pad_x == 0 && padded.pad_y == 0 && pad_x_hi == 0 && pad_y_hi == 0) {
    for (const std::vector<std::uint8_t>& level : grid.levels)
      padded.levels.push_back(level.data());
  } else {
    const auto w = static_cast<std::size_t>(grid.width);
    const auto pw = static_cast<std::size_t>(padded.width);
    const auto rows = static_cast<std::size_t>(grid.height + padded.pad_y + pad_y_hi);
    for (const std::vector<std::uint8_t>& level : grid.levels) {
      std::vector<std::uint8_t> copy(rows * pw, 0);
      for (std::size_t y = 0; y < static_cast<std::size_t>(grid.height); ++y) {
        std::copy_n(level.data() + y * w, w,
                    copy.data() + (y + static_cast<std::size_t>(padded.pad_y)) * pw +
                        static_cast<std::size_t>(padded.pad_x));
      }
      padded.storage.push_back(std::move(copy));
      padded.levels.push_back(padded.storage.back().data());
    }
  }
  const auto in_margins = [&](int v, int pad_lo, int size, int pad_hi) {
    return v - lo >= -pad_lo && v + hi < size + pad_hi;
  };
  for (RotatedScan& scan : scans) {
    scan.inside.reserve(scan.cells.size());
    for (const Eigen::Vector2i& cell : scan.cells) {
      if (!visible(cell)) continue;
      if (in_margins(cell.x(), padded.pad_x, grid.width, pad_x_hi) &&
          in_margins(cell.y(), padded.pad_y, grid.height, pad_y_hi)) {
        scan.inside.push_back(static_cast<std::ptrdiff_t>(cell.y() + padded.pad_y) * padded.width +
                              cell.x() + padded.pad_x);
      } else {
        scan.border.push_back(cell);
      }
    }
  }

  Search search{grid, padded, scans, window, 255.0 * static_cast<double>(source.size()), 0};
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
  const Candidate best =
      search.Branch(candidates.data(), candidates.data() + candidates.size(), top, none);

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
  for (const Eigen::Vector2i& cell : scans[static_cast<std::size_t>(best.angle)].cells) {
    if (grid.At(0, cell.x() + best.x, cell.y() + best.y) >= hit_value) ++hits;
  }
  r.hit_fraction = static_cast<double>(hits) / static_cast<double>(source.size());
  if (o.ambiguity_distance > 0.0) {
    search.exclude_radius = o.ambiguity_distance / res;
    search.exclude_x = best.x;
    search.exclude_y = best.y;
    Candidate floor;
    floor.score = std::max(o.min_score, o.ambiguity_ratio * best.score);
    floor.angle = -1;
    const Candidate second =
        search.Branch(candidates.data(), candidates.data() + candidates.size(), top, floor);
    r.evaluated = search.evaluated;
    if (second.angle >= 0) {
      r.ambiguous = true;
      r.second_score = second.score;
      r.second = Pose2(guess.x() + second.x * res, guess.y() + second.y * res,
                       headings[static_cast<std::size_t>(second.angle)]);
    }
  }
  return r;
}

}  // namespace slam2d
