// SPDX-License-Identifier: MIT
#include "slam2d/frontend/correlative_matcher.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "correlative_search.h"

namespace slam2d {
namespace {

using detail::Candidate;

CorrelativeResult Fail(std::string message, const Pose2& guess) {
  CorrelativeResult r;
  r.message = std::move(message);
  r.T_target_source = guess;
  return r;
}

/// Why the inputs cannot be matched, if they cannot.
std::optional<std::string> InputProblem(const PointCloud2& source, const LikelihoodGrid& grid,
                                        const Pose2& guess, const CorrelativeOptions& o) {
  if (!guess.vector().allFinite()) return "initial guess is not finite";
  if (grid.empty()) return "empty target grid";
  if (source.empty()) return "empty source";
  if (!(o.linear_window >= 0.0) || !(o.angular_window >= 0.0) || !(o.angular_step >= 0.0) ||
      o.linear_window > 1000.0 || o.angular_window > 4.0) {
    return "invalid correlative options";
  }
  for (const Eigen::Vector2d& p : source) {
    if (!p.allFinite()) return "source has a non-finite point";
  }
  return std::nullopt;
}

/// m, the range of the source point farthest from the source's origin.
double MaxRange(const PointCloud2& source) {
  double max_range = 0.0;
  for (const Eigen::Vector2d& p : source) max_range = std::max(max_range, p.norm());
  return max_range;
}

Pose2 PoseOf(const Candidate& c, const Pose2& guess, const std::vector<double>& headings,
             double res) {
  return Pose2(guess.x() + c.x * res, guess.y() + c.y * res,
               headings[static_cast<std::size_t>(c.angle)]);
}

/// Fraction of the source points at `best` whose fine cell is within hit_distance of the
/// target, by the cell's value.
double HitFraction(const detail::RotatedScan& scan, const Candidate& best,
                   const LikelihoodGrid& grid, const CorrelativeOptions& o) {
  const double hit_value =
      255.0 * std::exp(-o.hit_distance * o.hit_distance / (2.0 * grid.sigma * grid.sigma));
  std::size_t hits = 0;
  for (const Eigen::Vector2i& cell : scan.cells) {
    if (grid.At(0, cell.x() + best.x, cell.y() + best.y) >= hit_value) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(scan.cells.size());
}

/// The ambiguity test: the best placement beyond ambiguity_distance of `best` that scores at
/// least ambiguity_ratio of it (and min_score), if any.
std::optional<Candidate> SecondBest(detail::BranchAndBound& search,
                                    const std::vector<Candidate>& candidates, int top,
                                    const Candidate& best, const CorrelativeOptions& o,
                                    double res) {
  search.exclude_radius = o.ambiguity_distance / res;
  search.exclude_x = best.x;
  search.exclude_y = best.y;
  Candidate floor;
  floor.score = std::max(o.min_score, o.ambiguity_ratio * best.score);
  floor.angle = -1;
  const Candidate second =
      search.Branch(candidates.data(), candidates.data() + candidates.size(), top, floor);
  if (second.angle < 0) return std::nullopt;
  return second;
}

}  // namespace

CorrelativeResult MatchCorrelative(const PointCloud2& source, const LikelihoodGrid& grid,
                                   const Pose2& guess, const CorrelativeOptions& o) {
  if (auto problem = InputProblem(source, grid, guess, o)) return Fail(*problem, guess);
  const double res = grid.resolution;
  const detail::SearchLattice lattice = detail::MakeLattice(grid, o, MaxRange(source));
  detail::RotatedScans rotated = detail::RotateScans(source, grid, guess, lattice);
  const detail::PaddedLevels padded = detail::PadLevels(grid, rotated, lattice);
  for (detail::RotatedScan& scan : rotated.scans) detail::IndexReads(grid, padded, lattice, scan);

  detail::PlacementScorer scorer{grid, padded, rotated.scans,
                                 255.0 * static_cast<double>(source.size()), 0};
  const std::vector<Candidate> candidates = detail::TopCandidates(scorer, lattice);
  detail::BranchAndBound search{scorer, lattice.window};
  Candidate none;
  none.score = o.min_score;
  none.angle = -1;
  const Candidate best =
      search.Branch(candidates.data(), candidates.data() + candidates.size(), lattice.top, none);

  CorrelativeResult r;
  r.evaluated = scorer.evaluated;
  if (best.angle < 0) {
    r.message = "no placement scored above min_score " + std::to_string(o.min_score);
    r.T_target_source = guess;
    return r;
  }
  r.found = true;
  r.score = best.score;
  r.T_target_source = PoseOf(best, guess, rotated.headings, res);
  r.hit_fraction = HitFraction(rotated.scans[static_cast<std::size_t>(best.angle)], best, grid, o);
  if (o.ambiguity_distance > 0.0) {
    const std::optional<Candidate> second =
        SecondBest(search, candidates, lattice.top, best, o, res);
    r.evaluated = scorer.evaluated;
    if (second) {
      r.ambiguous = true;
      r.second_score = second->score;
      r.second = PoseOf(*second, guess, rotated.headings, res);
    }
  }
  return r;
}

}  // namespace slam2d
