// SPDX-License-Identifier: MIT
#include "tf_tree.h"

#include <cmath>
#include <set>

#include "slam2d/core/error.h"

namespace slam2d::bag {

double ToSeconds(RosTime t) {
  if (t.nsec % 1000 == 0) {
    // Exact integer microseconds, one correctly rounded division: strtod's answer.
    return static_cast<double>(t.sec * 1000000 + static_cast<std::int64_t>(t.nsec / 1000)) / 1e6;
  }
  return static_cast<double>(t.sec) + static_cast<double>(t.nsec) * 1e-9;
}

Pose2 ToPose2(const Transform3& t) {
  // A rotation about z alone (a planar robot's): 2 atan2(z, w), which has no cancellation;
  // otherwise the yaw of the ZYX Euler angles.
  const double yaw =
      t.qx == 0.0 && t.qy == 0.0
          ? 2.0 * std::atan2(t.qz, t.qw)
          : std::atan2(2.0 * (t.qw * t.qz + t.qx * t.qy), 1.0 - 2.0 * (t.qy * t.qy + t.qz * t.qz));
  return Pose2(t.x, t.y, yaw);
}

void TfTree::Add(const TransformMessage& m) {
  auto [it, inserted] = edges_.try_emplace(m.child);
  Edge& e = it->second;
  if (inserted) {
    e.parent = m.parent;
    e.moving = !m.is_static;
  } else if (e.from_odometry) {
    return;
  } else if (e.parent != m.parent) {
    ++conflicts_;
    return;
  }
  if (!m.is_static) e.moving = true;
  e.samples.push_back({ToSeconds(m.stamp), ToPose2(m.transform)});
}

void TfTree::AddOdometry(const OdometryMessage& m) {
  Edge& e = edges_[m.child_frame_id];
  if (!e.from_odometry) e = Edge{m.frame_id, true, true, {}, nullptr};
  if (e.parent != m.frame_id) {
    ++conflicts_;
    return;
  }
  e.samples.push_back({ToSeconds(m.stamp), ToPose2(m.pose)});
}

void TfTree::Finish() {
  for (auto& [child, e] : edges_) {
    if (e.moving) e.lookup = std::make_unique<PoseLookup>(e.samples);
  }
}

bool TfTree::Has(const std::string& frame) const {
  if (edges_.count(frame) != 0) return true;
  for (const auto& [child, e] : edges_) {
    if (e.parent == frame) return true;
  }
  return false;
}

bool TfTree::IsMoving(const std::string& child) const {
  const auto it = edges_.find(child);
  return it != edges_.end() && it->second.moving;
}

std::vector<std::string> TfTree::ChainToRoot(const std::string& frame) const {
  std::vector<std::string> chain{frame};
  std::set<std::string> seen{frame};
  for (auto it = edges_.find(frame); it != edges_.end(); it = edges_.find(chain.back())) {
    const std::string& parent = it->second.parent;
    if (!seen.insert(parent).second) {
      std::string loop;
      for (const std::string& f : chain) loop += f + " -> ";
      throw Error(path_ + ": tf loop: " + loop + parent);
    }
    chain.push_back(parent);
  }
  return chain;
}

std::optional<Pose2> TfTree::EdgeAt(const Edge& e, double t) const {
  if (!e.moving) return e.samples.back().pose;  // static: the latest value
  return e.lookup->At(t);
}

std::optional<Pose2> TfTree::Lookup(const std::string& target, const std::string& source,
                                    double t) const {
  if (target == source) return Pose2();
  const std::vector<std::string> up_source = ChainToRoot(source);
  const std::vector<std::string> up_target = ChainToRoot(target);
  // The lowest common ancestor: the first frame of the source's chain that the target's has.
  const std::set<std::string> target_set(up_target.begin(), up_target.end());
  std::size_t common = 0;
  while (common < up_source.size() && target_set.count(up_source[common]) == 0) ++common;
  if (common == up_source.size()) return std::nullopt;
  // T_ancestor_frame along a chain.
  auto up_to = [&](const std::vector<std::string>& chain,
                   const std::string& ancestor) -> std::optional<Pose2> {
    Pose2 T_anc_frame;
    for (std::size_t i = 0; chain[i] != ancestor; ++i) {
      const std::optional<Pose2> T_parent_child = EdgeAt(edges_.at(chain[i]), t);
      if (!T_parent_child) return std::nullopt;
      T_anc_frame = *T_parent_child * T_anc_frame;
    }
    return T_anc_frame;
  };
  const std::optional<Pose2> T_anc_source = up_to(up_source, up_source[common]);
  const std::optional<Pose2> T_anc_target = up_to(up_target, up_source[common]);
  if (!T_anc_source || !T_anc_target) return std::nullopt;
  return T_anc_target->inverse() * *T_anc_source;
}

std::vector<TfTree::EdgeInfo> TfTree::Edges() const {
  std::vector<EdgeInfo> out;
  for (const auto& [child, e] : edges_)
    out.push_back({e.parent, child, e.moving, e.samples.size()});
  return out;
}

}  // namespace slam2d::bag
