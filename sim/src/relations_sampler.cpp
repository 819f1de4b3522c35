// SPDX-License-Identifier: MIT
#include "slam2d/sim/relations_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slam2d::sim {

std::vector<Relation> SampleRelations(const Trajectory& truth, const RelationSamplingOptions& o,
                                      Rng& rng) {
  std::vector<Relation> out;
  if (truth.size() < 2) return out;
  // Key scans and the path length (m) at each.
  std::vector<std::size_t> keys{0};
  std::vector<double> key_travel{0.0};
  double travel = 0.0;
  for (std::size_t k = 1; k < truth.size(); ++k) {
    travel += (truth[k].pose.translation() - truth[k - 1].pose.translation()).norm();
    const Pose2 d = truth[keys.back()].pose.between(truth[k].pose);
    if (d.translation().norm() >= o.local_spacing || std::abs(d.theta()) >= o.local_angle) {
      keys.push_back(k);
      key_travel.push_back(travel);
    }
  }
  auto relation = [&](std::size_t i, std::size_t j) {
    return Relation{truth[i].timestamp, truth[j].timestamp, truth[i].pose.between(truth[j].pose)};
  };
  for (std::size_t n = 1; n < keys.size(); ++n) out.push_back(relation(keys[n - 1], keys[n]));

  // Loop closures: for each key scan, the closest earlier key scan from another visit.
  for (std::size_t n = 0; n < keys.size(); ++n) {
    const Pose2& p = truth[keys[n]].pose;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_m = keys.size();
    for (std::size_t m = 0; m < n; ++m) {
      if (key_travel[n] - key_travel[m] < o.loop_min_travel)
        break;  // later ones are closer along the path
      const Pose2& q = truth[keys[m]].pose;
      const double dist = (p.translation() - q.translation()).norm();
      if (dist < o.loop_max_distance &&
          std::abs(NormalizeAngle(p.theta() - q.theta())) < o.loop_max_angle && dist < best) {
        best = dist;
        best_m = m;
      }
    }
    const bool keep =
        rng.Bernoulli(o.loop_keep_probability);  // drawn for every key: aligned stream
    if (best_m < keys.size() && keep) out.push_back(relation(keys[best_m], keys[n]));
  }
  std::stable_sort(out.begin(), out.end(), [](const Relation& a, const Relation& b) {
    return a.t1 != b.t1 ? a.t1 < b.t1 : a.t2 < b.t2;
  });
  return out;
}

}  // namespace slam2d::sim
