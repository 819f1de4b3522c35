// SPDX-License-Identifier: MIT
// Private: the pieces of MatchCorrelative. The search lattice and the source discretised per
// heading, the grid's levels with zero margins, the bound of a candidate placement, and the
// depth-first branch and bound over the levels (Hess et al. 2016, Sec. V).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/frontend/correlative_matcher.h"

namespace slam2d::detail {

/// The placements a match scores: headings guess.theta() + k * step for |k| <= n_angles, and
/// cell offsets [-window, window] on each axis, explored from level `top` (2^top = stride).
struct SearchLattice {
  double step = 0.0;  ///< rad between headings
  int n_angles = 0;
  int window = 0;  ///< cells
  int top = 0;     ///< coarsest level of the grid
  int stride = 1;  ///< 2^top
  /// Reads of a point at cell v lie in [v - lo, v + hi]: the window, and ScoreChildren reads
  /// up to half a stride beyond it (children it then drops).
  int lo = 0, hi = 0;
};

/// The lattice for a source whose farthest point lies `max_range` from its origin. An
/// angular_step of 0 gives the step that moves that point by one cell (Cartographer's rule).
SearchLattice MakeLattice(const LikelihoodGrid& grid, const CorrelativeOptions& o,
                          double max_range);

/// The source at one heading: the grid cell of every point; then, of the points the search can
/// see (the others are outside the grid at every offset: they score 0), the padded linear
/// indices of those whose every read lies in the margins (`inside`), and the cells of the
/// rest (`border`, read with bounds checks; none unless the window exceeds the margins' cap).
struct RotatedScan {
  std::vector<Eigen::Vector2i> cells;
  std::vector<std::ptrdiff_t> inside;
  std::vector<Eigen::Vector2i> border;
};

/// The source at every heading of the lattice, and the bounding box of the visible cells
/// (empty, min > max, when no point is visible).
struct RotatedScans {
  std::vector<RotatedScan> scans;
  std::vector<double> headings;  ///< rad, of scans[a]
  Eigen::Vector2i cell_min, cell_max;
};

/// The source discretised once per heading (its `inside` and `border` still empty);
/// translations then shift integer cells.
RotatedScans RotateScans(const PointCloud2& source, const LikelihoodGrid& grid, const Pose2& guess,
                         const SearchLattice& lattice);

/// The grid's levels with zero margins, so that the scoring loops read most points without
/// bounds checks. Cell (x, y) of the grid is (x + pad_x, y + pad_y) here. Without margins
/// the grid's own levels are used.
struct PaddedLevels {
  std::vector<std::vector<std::uint8_t>> storage;
  std::vector<const std::uint8_t*> levels;
  int width = 0, pad_x = 0, pad_y = 0;
  int pad_x_hi = 0, pad_y_hi = 0;  ///< margins on the high sides
};

/// Margins so that every visible point's reads stay in the padded levels, each at most
/// 512 cells (bounded memory for huge windows: the points beyond are read with checks).
PaddedLevels PadLevels(const LikelihoodGrid& grid, const RotatedScans& rotated,
                       const SearchLattice& lattice);

/// Fills scan.inside and scan.border from scan.cells.
void IndexReads(const LikelihoodGrid& grid, const PaddedLevels& padded,
                const SearchLattice& lattice, RotatedScan& scan);

struct Candidate {
  int angle = 0;     ///< index into the rotated scans
  int x = 0, y = 0;  ///< offset in cells
  double score = 0.0;
};

/// Scores of placements at a level: the mean over the source points of the level's values,
/// divided by 255, an upper bound of the score of every finer placement the candidate covers.
struct PlacementScorer {
  const LikelihoodGrid& grid;
  const PaddedLevels& padded;
  const std::vector<RotatedScan>& scans;
  double norm = 1.0;  ///< 255 * number of source points
  std::size_t evaluated = 0;

  double Score(int h, const Candidate& c);
  /// The four children of `c` (offsets {0, half} x {0, half}, x first) scored at level h in
  /// one pass over the points; sums[k] is the k-th child's sum of values.
  void ScoreChildren(int h, const Candidate& c, int half, unsigned sums[4]) const;
};

/// Every top-level candidate of the lattice, scored and sorted best first.
std::vector<Candidate> TopCandidates(PlacementScorer& scorer, const SearchLattice& lattice);

/// Depth-first branch and bound over the levels (Hess et al. 2016, Sec. V).
struct BranchAndBound {
  PlacementScorer& scorer;
  int window = 0;  ///< cells
  /// Offsets within `exclude_radius` cells of (exclude_x, exclude_y) are skipped (< 0: none).
  double exclude_radius = -1.0;
  int exclude_x = 0, exclude_y = 0;

  /// Every offset a level-h candidate covers ([x, x + 2^h) x [y, y + 2^h)) is excluded: its
  /// farthest corner lies within the disc.
  bool Excluded(const Candidate& c, int h) const;
  /// The best level-0 candidate under [first, last) (scored at level h, sorted best first)
  /// that beats `best`, else `best`.
  Candidate Branch(const Candidate* first, const Candidate* last, int h, Candidate best);
};

}  // namespace slam2d::detail
