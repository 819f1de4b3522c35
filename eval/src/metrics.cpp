// SPDX-License-Identifier: MIT
#include "slam2d/eval/metrics.h"

#include <cmath>

#include "slam2d/core/pose_lookup.h"

namespace slam2d {

namespace {
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
}

RelationError ComputeRelationError(const Pose2& T_w_1, const Pose2& T_w_2, const Pose2& T_1_2_gt) {
  const Pose2 E = T_w_1.between(T_w_2) * T_1_2_gt.inverse();
  RelationError e;
  e.translation_m = E.translation().norm();
  e.rotation_rad = std::abs(E.theta());  // theta is in (-pi, pi]
  return e;
}

RelationsMetric ComputeRelationsMetric(const Trajectory& estimate,
                                       const std::vector<Relation>& relations,
                                       const RelationsMetricOptions& options) {
  const PoseLookup lookup(estimate);
  RelationsMetric m;
  m.count = relations.size();
  for (std::size_t i = 0; i < relations.size(); ++i) {
    const Relation& r = relations[i];
    const auto p1 = lookup.At(r.t1, options.max_gap_s);
    const auto p2 = lookup.At(r.t2, options.max_gap_s);
    if (!p1 || !p2) {
      m.outside_indices.push_back(i);
      continue;
    }
    if (!lookup.HasExact(r.t1) || !lookup.HasExact(r.t2)) ++m.interpolated;
    RelationError e = ComputeRelationError(*p1, *p2, r.T_1_2);
    e.t1 = r.t1;
    e.t2 = r.t2;
    m.errors.push_back(e);
  }
  m.scored = m.errors.size();
  m.outside = m.outside_indices.size();

  std::vector<double> t_abs, t_sq, r_abs, r_sq;
  for (const RelationError& e : m.errors) {
    t_abs.push_back(e.translation_m);
    t_sq.push_back(e.translation_m * e.translation_m);
    const double deg = e.rotation_rad * kRadToDeg;
    r_abs.push_back(deg);
    r_sq.push_back(deg * deg);
  }
  m.translation_abs_m = MeanAndSampleStd(t_abs);
  m.translation_sq_m2 = MeanAndSampleStd(t_sq);
  m.rotation_abs_deg = MeanAndSampleStd(r_abs);
  m.rotation_sq_deg2 = MeanAndSampleStd(r_sq);
  return m;
}

std::vector<Relation> RelationsFromTrajectory(
    const Trajectory& trajectory, const std::vector<std::pair<double, double>>& stamp_pairs) {
  const PoseLookup lookup(trajectory);
  std::vector<Relation> relations;
  for (const auto& [t1, t2] : stamp_pairs) {
    const auto p1 = lookup.At(t1), p2 = lookup.At(t2);
    if (p1 && p2) relations.push_back({t1, t2, p1->between(*p2)});
  }
  return relations;
}

}  // namespace slam2d
