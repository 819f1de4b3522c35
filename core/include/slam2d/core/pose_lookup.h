// SPDX-License-Identifier: MIT
// Pose of a trajectory at a timestamp, for trajectories whose stamps need not be monotonic.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <unordered_map>

#include "slam2d/core/trajectory.h"

namespace slam2d {

/// Looks poses up by timestamp. An exact match (same stamp to the microsecond, the precision of
/// TUM and relations files) is answered from a hash map built over the trajectory *in file
/// order*, so it works on logs whose stamps step backwards (intel.clf has 631 such steps); the
/// first pose wins if a stamp repeats. Any other stamp is interpolated (translation linearly,
/// heading along the shorter arc) between its neighbours in a sorted copy, see PoseAt.
class PoseLookup {
 public:
  explicit PoseLookup(const Trajectory& trajectory);

  /// The pose at `t` (s): exact match, else interpolation when `t` lies within
  /// [first stamp, last stamp] and the neighbours are at most `max_gap_s` apart; else nullopt.
  std::optional<Pose2> At(double t,
                          double max_gap_s = std::numeric_limits<double>::infinity()) const;
  /// True when `t` matches a stamp of the trajectory exactly (to the microsecond).
  bool HasExact(double t) const { return exact_.count(Key(t)) != 0; }

  std::size_t size() const { return sorted_.size(); }
  double frontStamp() const { return sorted_.empty() ? 0.0 : sorted_.front().timestamp; }
  double backStamp() const { return sorted_.empty() ? 0.0 : sorted_.back().timestamp; }
  /// Number of stamps that repeat an earlier one (they are ignored for exact matches).
  std::size_t duplicateStamps() const { return duplicates_; }

 private:
  static std::int64_t Key(double t);

  Trajectory sorted_;
  std::unordered_map<std::int64_t, Pose2> exact_;
  std::size_t duplicates_ = 0;
};

}  // namespace slam2d
