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
/// (ChainStepCovariance, world frame) along a path of the graph from k to `cur`: the chain
/// between them, or the chain back from `cur` to a link's `to`, the link, and the chain between
/// its `from` and k. Any path bounds the uncertainty the whole graph leaves (every other edge
/// only shrinks it), so the smallest of them (by largest position sigma) is the region: a
/// place the graph closed a moment ago is a few centimetres away, not the back end's marginal
/// relative to the map's origin. Links are tried newest first, and each walk along the chain
/// stops where its sigma reaches `bound`'s or a region already found is smaller, so the work
/// is bounded by the keyframes within reach. Regions no smaller than `bound` are not kept.
class PathRegions {
 public:
  /// Recomputes the regions for `cur` (keyframes 0 .. cur; links with from, to <= cur).
  void Compute(std::size_t cur, const ChainView& chain, const std::vector<GraphLink>& links,
               const Eigen::Matrix3d& bound);
  /// Keyframe k's region: the smallest path's, or `bound` where none is smaller.
  const Eigen::Matrix3d& Of(std::size_t k) const;
  /// The largest position sigma of Of(k).
  double SigmaOf(std::size_t k) const;

 private:
  /// Records `cov` (position sigma `sigma`) as k's region where it is smaller than what k has.
  bool Offer(std::size_t k, const Eigen::Matrix3d& cov, double sigma);
  bool Has(std::size_t k) const { return k < stamp_.size() && stamp_[k] == epoch_; }

  Eigen::Matrix3d bound_ = Eigen::Matrix3d::Zero();
  double bound_sigma_ = 0.0;
  std::uint32_t epoch_ = 0;
  std::vector<std::uint32_t> stamp_;  ///< == epoch_: region_[k] holds this computation's
  std::vector<Eigen::Matrix3d> region_;
  std::vector<double> sigma_;
  std::vector<Eigen::Matrix3d> back_;  ///< back_[i]: cur's covariance with keyframe cur - i fixed
};

}  // namespace slam2d::pipeline
