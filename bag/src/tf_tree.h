// SPDX-License-Identifier: MIT
// The frames of a bag (tf, tf_static and odometry messages) projected to the plane, and
// transforms between them at a time: each moving edge interpolated at the stamp.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bag_messages.h"
#include "slam2d/core/pose2.h"
#include "slam2d/core/pose_lookup.h"
#include "slam2d/core/trajectory.h"

namespace slam2d::bag {

/// Projects a 3-D transform to SE(2): x, y and the yaw of its rotation.
Pose2 ToPose2(const Transform3& t);

class TfTree {
 public:
  /// `path` names the bag in errors.
  explicit TfTree(std::string path) : path_(std::move(path)) {}

  /// T_parent_child at the message's stamp. A child keeps the first parent it is given;
  /// later messages naming another parent are counted in conflicts().
  void Add(const TransformMessage& m);
  /// An odometry message as the edge frame_id -> child_frame_id; it replaces any tf edge of
  /// that child (the odometry topic wins over /tf).
  void AddOdometry(const OdometryMessage& m);
  /// Builds the interpolation tables; call after the last Add.
  void Finish();

  /// T_target_source at time `t` (s), or nullopt when the frames are not connected or a moving
  /// edge between them has no sample around `t`. Throws Error on a tf loop.
  std::optional<Pose2> Lookup(const std::string& target, const std::string& source, double t) const;

  /// The frames from `frame` up to its root (frame first). Throws Error on a tf loop.
  std::vector<std::string> ChainToRoot(const std::string& frame) const;
  bool Has(const std::string& frame) const;
  /// True when the edge to `child`'s parent moves (tf or odometry, not tf_static).
  bool IsMoving(const std::string& child) const;

  struct EdgeInfo {
    std::string parent, child;
    bool moving = false;
    std::size_t samples = 0;
  };
  std::vector<EdgeInfo> Edges() const;
  std::size_t conflicts() const { return conflicts_; }

 private:
  struct Edge {
    std::string parent;
    bool moving = false;
    bool from_odometry = false;
    Trajectory samples;                  // file order
    std::unique_ptr<PoseLookup> lookup;  // moving edges, after Finish
  };
  std::optional<Pose2> EdgeAt(const Edge& e, double t) const;

  std::string path_;
  std::map<std::string, Edge> edges_;  // by child frame
  std::size_t conflicts_ = 0;
};

}  // namespace slam2d::bag
