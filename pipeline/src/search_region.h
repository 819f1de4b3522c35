// SPDX-License-Identifier: MIT
// The loop search's region for each candidate: the newest keyframe's uncertainty relative to
// the candidate, bounded along the graph's paths between them (internal to the pipeline).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d::pipeline {

/// An edge of the graph besides the keyframe chain: a loop closure, or a resumed run's tie to
/// the session, between keyframes `from` and `to`, with its covariance in `to`'s frame.
struct GraphLink {
  std::size_t from = 0, to = 0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
};

/// What PathRegions needs of the graph: keyframe poses, and the covariance each chain edge (the
/// one into keyframe k, in k's frame) adds to the search (its edge's plus the drift model's;
/// keyframes with no chain edge into them, the first of a run, give a huge one).
struct ChainView {
  std::function<Pose2(std::size_t)> pose;
  std::function<Eigen::Matrix3d(std::size_t)> edge_cov;
};

/// For the newest keyframe `cur`, the covariance of its pose with keyframe k held fixed, summed
/// (ChainStepCovariance, world frame) along a path of the graph from k to `cur` over chain
/// edges and links. Any path bounds the uncertainty the whole graph leaves (every other edge
/// only shrinks it), so the smallest found is the region: a place the graph closed a moment ago
/// is a few centimetres away, and a traversal tied to it by older closures little more, not
/// the back end's marginal relative to the map's origin. The paths are those of least position
/// variance (the trace, which adds up along a path: Dijkstra from `cur`); the search stops
/// where a path's largest position sigma reaches `bound`'s, so it costs what lies within reach.
/// Regions no smaller than `bound` are not kept.
class PathRegions {
 public:
  /// Recomputes the regions for `cur` (keyframes 0 .. cur). `links` only grows between calls
  /// (the graph's, in the order added); those with an end beyond `cur` are not used.
  void Compute(std::size_t cur, const ChainView& chain, const std::vector<GraphLink>& links,
               const Eigen::Matrix3d& bound);
  /// Keyframe k's region: the smallest path's, or `bound` where none is smaller.
  const Eigen::Matrix3d& Of(std::size_t k) const;
  /// The largest position sigma of Of(k).
  double SigmaOf(std::size_t k) const;

 private:
  bool Has(std::size_t k) const { return k < stamp_.size() && stamp_[k] == epoch_; }
  /// Makes room for keyframes 0 .. cur and indexes the links added since the last call.
  void Grow(std::size_t cur, const std::vector<GraphLink>& links);

  Eigen::Matrix3d bound_ = Eigen::Matrix3d::Zero();
  double bound_sigma_ = 0.0;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> stamp_;  ///< == epoch_: region_[k] is this computation's
  std::vector<std::uint8_t> done_;    ///< region_[k] is final (popped)
  std::vector<Eigen::Matrix3d> region_;
  std::vector<double> trace_, sigma_;
  std::vector<std::vector<std::uint32_t>> links_at_;  ///< indices into links, by keyframe
  std::size_t links_seen_ = 0;
};

}  // namespace slam2d::pipeline
