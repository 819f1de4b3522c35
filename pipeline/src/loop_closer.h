// SPDX-License-Identifier: MIT
// Online loop closure: candidates around the newest keyframe, each verified by a correlative
// search and ICP against its submap, checked against the graph, added as an edge.
#pragma once

#include <functional>
#include <vector>

#include "keyframe_graph.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/pipeline/pipeline_observer.h"
#include "search_region.h"
#include "submap_cache.h"

namespace slam2d::pipeline {

/// Counts of what loop closure did, for PipelineStats.
struct LoopClosureCounts {
  std::size_t candidates = 0, accepted = 0, rejected_icp = 0, rejected_degenerate = 0;
  std::size_t degenerate_partial = 0, ambiguous_partial = 0, rejected_alias = 0;
  std::size_t rejected_outside_window = 0, rejected_context = 0, rejected_gate = 0;
  std::size_t rejected_free_space = 0;
  std::size_t chain_gated = 0;
  /// Accepted closures whose candidate lay farther than 8 m from the estimate or whose
  /// correction exceeded 3 m: out of reach of a fixed 8 m radius and 3 m window.
  std::size_t beyond_fixed_caps = 0;
  /// m, the search radius of each search with candidates (path_regions: of each candidate)
  std::vector<float> radii;
  std::vector<float> linear_windows;  ///< m, the correlative window of each candidate searched
};

class LoopCloser {
 public:
  explicit LoopCloser(const PipelineConfig& config);

  /// Verifies the candidates for the newest keyframe of `graph` and adds the accepted
  /// closures to it. Returns whether any was accepted (the graph then needs re-optimising).
  /// `log_start`: the log's first stamp, for the observer's times.
  bool Search(KeyframeGraph& graph, double log_start, PipelineObserver* observer);

  const LoopClosureCounts& counts() const { return counts_; }

 private:
  /// The earlier keyframes to verify against the newest: the nearest of each earlier traversal
  /// within `radius` (and, given `reach`, its own reach(k)), at most max_candidates, skipping
  /// traversals a recent closure tied.
  std::vector<std::size_t> Candidates(const KeyframeGraph& graph, double radius,
                                      const std::function<double(std::size_t)>& reach) const;
  /// The uncertainty each candidate is gated with: the newest keyframe's marginal, or where
  /// smaller (loop_closure.chain_gate) the covariance accumulated along the keyframe chain.
  std::vector<Eigen::Matrix3d> GateCovariances(const KeyframeGraph& graph,
                                               const std::vector<std::size_t>& chosen) const;
  /// Verifies candidate `c` against the newest keyframe (LoopClosureOptions); adds the edge
  /// when accepted. Within a small uncertainty (the scaled sigmas of the newest keyframe's
  /// marginal) ICP from the estimate suffices; otherwise a correlative search over the
  /// uncertainty window brings ICP into its basin. The chi2 gate uses `gate_cov`.
  LoopVerdict TryCandidate(KeyframeGraph& graph, std::size_t c, double sigma_xy, double sigma_theta,
                           const Eigen::Matrix3d& gate_cov, LoopCandidateEvent& event);

  /// Counts an accepted closure (`measured` against the estimate `guess`).
  void CountAccepted(const Pose2& guess, const Pose2& measured, bool degenerate, bool ambiguous);
  /// Whether the recent keyframes' context, searched over `window` against candidate `c`'s
  /// surroundings from `guess`, confirms `measured` in the directions it observes (all but
  /// `unobserved`, a unit vector in the current keyframe's frame, when non-zero).
  bool ContextAgrees(const KeyframeGraph& graph, std::size_t c, const Pose2& guess,
                     const Pose2& measured, const Eigen::Vector2d& unobserved,
                     const CorrelativeOptions& window) const;

  LoopClosureOptions options_;
  IcpOptions icp_;
  MatchNoiseFloor match_noise_;
  double voxel_size_;
  SubmapCache submaps_;
  PathRegions regions_;
  LoopClosureCounts counts_;
};

}  // namespace slam2d::pipeline
