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

/// `laps` laps of a square with `side` 1-m steps per side, turning left at each corner, so the
/// true heading grows by 2 pi per lap (the poses hold it wrapped). Odometry between consecutive
/// nodes; from every lap after the first, two loop closures back to the same place on the
/// first lap (at a lap's first step and half-way). Measurements exact unless `noise` > 0 (m
/// and rad); non-diagonal information. Node poses are the ground truth.
inline PoseGraph MakeSquareLaps(int laps, int side, std::mt19937* rng, double noise) {
  PoseGraph g;
  std::normal_distribution<double> nd(0.0, 1.0);
  std::vector<Pose2> truth;
  Pose2 pose;
  const int n = 4 * side * laps + 1;
  for (int k = 0; k < n; ++k) {
    truth.push_back(pose);
    g.AddNode(NodeId(k), pose);
    const bool corner = (k + 1) % side == 0;
    pose = pose * Pose2(1.0, 0.0, corner ? 1.5707963267948966 : 0.0);
  }
  auto add = [&](int i, int j, EdgeKind kind, const Eigen::Matrix3d& info) {
    Pose2 z = truth[i].between(truth[j]);
    if (rng != nullptr && noise > 0.0) {
      z = z * Pose2(noise * nd(*rng), noise * nd(*rng), noise * nd(*rng));
    }
    g.AddEdge(Edge{NodeId(i), NodeId(j), z, info, kind});
  };
  Eigen::Matrix3d odometry, closure;
  odometry << 100, 10, 5, 10, 200, 3, 5, 3, 500;
  closure << 50, -5, 0, -5, 80, 2, 0, 2, 300;
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1, EdgeKind::kOdometry, odometry);
  for (int lap = 1; lap < laps; ++lap) {
    for (int j : {4 * side * lap + 1, 4 * side * lap + 2 * side + 1}) {
      add(j - 4 * side * lap, j, EdgeKind::kLoopClosure, closure);
    }
  }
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
