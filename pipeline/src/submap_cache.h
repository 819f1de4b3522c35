// SPDX-License-Identifier: MIT
// The online loop search's candidate submaps, kept between keyframes: consecutive keyframes
// search largely the same candidates (35-40 % of the candidates repeat on Intel and ACES).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "keyframe_graph.h"
#include "loop_match.h"
#include "slam2d/frontend/kd_tree.h"
#include "slam2d/frontend/likelihood_grid.h"

namespace slam2d::pipeline {

/// A candidate's submap (CandidateSubmap) as the search uses it: its KD-tree and, once asked
/// for, its likelihood grid.
class CandidateTarget {
 public:
  CandidateTarget(PointCloud2 submap, const LikelihoodGridOptions& grid_options)
      : tree_(std::move(submap)), grid_options_(grid_options) {}
  const KdTree2& tree() const { return tree_; }
  const PointCloud2& points() const { return tree_.points(); }
  /// BuildLikelihoodGrid of the points, built the first time it is asked for.
  const LikelihoodGrid& grid();

 private:
  KdTree2 tree_;
  LikelihoodGridOptions grid_options_;
  std::optional<LikelihoodGrid> grid_;
};

/// The last `capacity` candidate targets used, each kept while the keyframes it was merged
/// from are where they were (KeyframeGraph::pose_version) and its keyframe range is the same.
class SubmapCache {
 public:
  SubmapCache(const LoopClosureOptions& options, double voxel_size, std::size_t capacity);

  /// The target of candidate `center` in `graph`'s current state, kept or built (`extent`:
  /// SubmapRange's).
  CandidateTarget& Get(const KeyframeGraph& graph, std::size_t center,
                       const SubmapExtent& extent = {});

 private:
  struct Slot {
    std::size_t center = 0, first = 0, last = 0;
    std::uint64_t version = 0;
    std::uint64_t used = 0;  ///< when it was last asked for: the oldest is replaced
    std::unique_ptr<CandidateTarget> target;
  };
  LoopClosureOptions options_;
  double voxel_size_;
  std::size_t capacity_;
  std::uint64_t clock_ = 0;
  std::vector<Slot> slots_;
};

}  // namespace slam2d::pipeline
