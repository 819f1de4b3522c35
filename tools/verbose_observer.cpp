// SPDX-License-Identifier: MIT
#include "verbose_observer.h"

namespace slam2d::tools {

void VerboseObserver::OnTrackingMatch(const TrackingMatchEvent& e) {
  // ratio, std, axis: the match's translation information ratio, and its weakest direction's
  // sigma (m) and unit vector in the scan's frame.
  std::fprintf(out_,
               "track t=%.2f usable=%d it=%d inl=%.2f rmse=%.3f d=[%.3f %.3f %.3f] ratio=%.1f "
               "std=%.4f axis=[%.2f %.2f]\n",
               e.time, static_cast<int>(e.usable), e.iterations, e.inlier_ratio, e.rmse,
               e.correction.x(), e.correction.y(), e.correction.z(), e.translation_ratio,
               e.weakest_translation_std, e.weakest_translation.x(), e.weakest_translation.y());
}

void VerboseObserver::OnTrackingResearch(const TrackingResearchEvent& e) {
  std::fprintf(out_, "  research score=%.2f usable=%d inl=%.2f rmse=%.3f d=[%.3f %.3f %.3f]\n",
               e.score, static_cast<int>(e.usable), e.inlier_ratio, e.rmse, e.correction.x(),
               e.correction.y(), e.correction.z());
}

void VerboseObserver::OnMovedPoints(double timestamp, const PointCloud2& points) {
  for (const auto& p : points)
    std::fprintf(out_, "moved t=%.3f p=%.3f %.3f\n", timestamp, p.x(), p.y());
}

void VerboseObserver::OnLoopCandidate(const LoopCandidateEvent& e) {
  const char* why = nullptr;
  switch (e.verdict) {
    case LoopVerdict::kRejectedCorrelative:
      why = "correlative";
      break;
    case LoopVerdict::kRejectedIcp:
      why = "icp";
      break;
    case LoopVerdict::kRejectedAlias:
      why = "alias";
      break;
    case LoopVerdict::kRejectedOutsideWindow:
      why = "outside window";
      break;
    case LoopVerdict::kRejectedContext:
      why = "context";
      break;
    case LoopVerdict::kRejectedFreeSpace:
      why = "free space";
      break;
    case LoopVerdict::kRejectedDegenerate:
      why = "degenerate";
      break;
    case LoopVerdict::kAccepted:
    case LoopVerdict::kRejectedGate:
      break;
  }
  const Eigen::Vector3d& r = e.correction;
  if (why != nullptr) {
    std::fprintf(out_, "reject %s t=%.1f cur=%zu cand=%zu r=[%.3f %.3f %.3f] rmse=%.3f\n", why,
                 e.time, e.current, e.candidate, r.x(), r.y(), r.z(), e.rmse);
    return;
  }
  std::fprintf(out_,
               "loop t=%.1f/%.1f cur=%zu cand=%zu sxy=%.3f sth=%.3f search=%d score=%.2f "
               "r=[%.3f %.3f %.3f] inl=%.2f rmse=%.3f chi2=%.1f win=%.2f amb=%.2f fsc=%.3f deg=%d%s\n",
               e.time, e.candidate_time, e.current, e.candidate, e.sigma_xy, e.sigma_theta,
               static_cast<int>(e.searched), e.score, r.x(), r.y(), r.z(), e.inlier_ratio, e.rmse,
               e.chi2, e.linear_window, e.ambiguity, e.free_space_conflict,
               static_cast<int>(e.degenerate),
               e.verdict == LoopVerdict::kAccepted ? " accepted" : " gated");
}

}  // namespace slam2d::tools
