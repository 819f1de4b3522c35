// SPDX-License-Identifier: MIT
// Small synthetic pose graphs for the back-end tests.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include "slam2d/core/pose_graph.h"

namespace slam2d::testing {

/// `n` nodes on a circle of `radius` m (heading along the circle), odometry between
/// consecutive nodes, loop closures n-1 -> 0 and n/2 -> 0. Measurements are exact unless
/// `noise` > 0 (m; 0.1 * noise rad). Node poses are the ground truth.
inline PoseGraph MakeLoop(int n, double radius, std::mt19937* rng = nullptr, double noise = 0.0) {
  PoseGraph g;
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<Pose2> truth;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * 3.14159265358979323846 * k / n;
    truth.emplace_back(radius * std::cos(a), radius * std::sin(a), a + 1.5707963267948966);
    g.AddNode(NodeId(k), truth.back());
  }
  auto add = [&](int i, int j, EdgeKind kind) {
    Pose2 z = truth[i].between(truth[j]);
    if (rng != nullptr && noise > 0.0) {
      z = z * Pose2(noise * nd(*rng), noise * nd(*rng), 0.1 * noise * nd(*rng));
    }
    Edge e{NodeId(i), NodeId(j), z, Eigen::Matrix3d::Identity(), kind};
    e.information.diagonal() << 100.0, 100.0, 1000.0;
    g.AddEdge(e);
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1, EdgeKind::kOdometry);
  add(n - 1, 0, EdgeKind::kLoopClosure);
  add(n / 2, 0, EdgeKind::kLoopClosure);
  return g;
}

/// Perturbs every node's pose.
inline void Perturb(PoseGraph& g, std::mt19937& rng, double sigma_t, double sigma_r) {
  std::normal_distribution<double> nd(0.0, 1.0);
  for (Node& n : g.nodes()) {
    n.pose = Pose2(n.pose.x() + sigma_t * nd(rng), n.pose.y() + sigma_t * nd(rng),
                   n.pose.theta() + sigma_r * nd(rng));
  }
}

}  // namespace slam2d::testing
