// SPDX-License-Identifier: MIT
// `slam2d run --verbose`: the pipeline's decisions, one line each, on a stream.
#pragma once

#include <cstdio>

#include "slam2d/pipeline/pipeline_observer.h"

namespace slam2d::tools {

/// Prints each tracking match (`track`), tracking re-search (`  research`), moved point
/// (`moved`) and loop-closure candidate (`loop` when it reached the chi2 gate, `reject WHY`
/// otherwise), with the times in s since the log's first scan.
class VerboseObserver : public PipelineObserver {
 public:
  explicit VerboseObserver(std::FILE* out) : out_(out) {}
  void OnTrackingMatch(const TrackingMatchEvent& e) override;
  void OnTrackingResearch(const TrackingResearchEvent& e) override;
  void OnMovedPoints(double timestamp, const PointCloud2& points) override;
  void OnLoopCandidate(const LoopCandidateEvent& e) override;

 private:
  std::FILE* out_;
};

}  // namespace slam2d::tools
