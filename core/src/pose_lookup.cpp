// SPDX-License-Identifier: MIT
#include "slam2d/core/pose_lookup.h"

#include <algorithm>
#include <cmath>

namespace slam2d {

std::int64_t PoseLookup::Key(double t) { return std::llround(t * 1e6); }

PoseLookup::PoseLookup(const Trajectory& trajectory) : sorted_(trajectory) {
  exact_.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) {
    if (!exact_.emplace(Key(p.timestamp), p.pose).second) ++duplicates_;
  }
  // Stable, so repeated stamps keep file order and interpolation sees the first one.
  std::stable_sort(sorted_.begin(), sorted_.end(), [](const StampedPose& a, const StampedPose& b) {
    return a.timestamp < b.timestamp;
  });
}

std::optional<Pose2> PoseLookup::At(double t, double max_gap_s) const {
  if (!std::isfinite(t)) return std::nullopt;
  if (const auto it = exact_.find(Key(t)); it != exact_.end()) return it->second;
  return PoseAt(sorted_, t, max_gap_s);
}

}  // namespace slam2d
