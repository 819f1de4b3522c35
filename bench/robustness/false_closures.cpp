// SPDX-License-Identifier: MIT
#include "false_closures.h"

#include <cmath>
#include <numbers>
#include <random>

#include "slam2d/eval/alignment.h"
#include "slam2d/core/error.h"

namespace slam2d::bench {

std::vector<std::size_t> AddFalseClosures(PoseGraph& graph, std::size_t count,
                                          const FalseClosureOptions& options) {
  const std::size_t n = graph.numNodes();
  if (n < 3) throw Error("AddFalseClosures: the graph needs at least 3 nodes");
  std::vector<const Edge*> closures;
  for (const Edge& e : graph.edges()) {
    if (e.kind == EdgeKind::kLoopClosure) closures.push_back(&e);
  }
  std::vector<Eigen::Matrix3d> informations;
  for (const Edge* e : closures) informations.push_back(e->information);
  if (informations.empty()) informations.push_back(Eigen::Matrix3d::Identity());

  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> node(0, n - 1);
  std::uniform_int_distribution<std::size_t> info(0, informations.size() - 1);
  std::uniform_real_distribution<double> xy(-options.max_translation, options.max_translation);
  std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi);
  std::vector<std::size_t> added;
  while (added.size() < count) {
    const Node& a = graph.nodes()[node(rng)];
    const Node& b = graph.nodes()[node(rng)];
    if (std::llabs(a.id.value - b.id.value) <= 1) continue;  // not a loop closure by the reader's rule
    Edge e;
    e.from = a.id;
    e.to = b.id;
    e.measurement = Pose2(xy(rng), xy(rng), angle(rng));
    e.information = informations[info(rng)];
    e.kind = EdgeKind::kLoopClosure;
    added.push_back(graph.AddEdge(e));
  }
  return added;
}

double AlignedAte(const std::vector<Pose2>& estimate, const std::vector<Pose2>& reference) {
  if (estimate.size() != reference.size() || estimate.size() < 2) {
    throw Error("AlignedAte: estimate and reference need the same size (>= 2)");
  }
  std::vector<Eigen::Vector2d> src, ref;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    src.push_back(estimate[i].translation());
    ref.push_back(reference[i].translation());
  }
  const Pose2 T = AlignRigid2D(src, ref);
  double sum = 0.0;
  for (std::size_t i = 0; i < src.size(); ++i) sum += (T * src[i] - ref[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(src.size()));
}

std::vector<Pose2> Poses(const PoseGraph& graph) {
  std::vector<Pose2> poses;
  poses.reserve(graph.numNodes());
  for (const Node& node : graph.nodes()) poses.push_back(node.pose);
  return poses;
}

}  // namespace slam2d::bench
