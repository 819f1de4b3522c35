// SPDX-License-Identifier: MIT
#include "slam2d/eval/loop_closure_quality.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <optional>
#include <ostream>
#include <unordered_map>

#include "slam2d/core/pose_lookup.h"

namespace slam2d {
namespace {

double Ratio(std::size_t num, std::size_t den) {
  return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den);
}

/// Projection of a translation error onto the directions an edge constrains: the edge's
/// translation information with heading marginalised out (Schur complement) has eigenvalue
/// 1 / std^2 per eigen-direction; directions with std above `unconstrained_std` are dropped.
struct Constrained {
  Eigen::Matrix2d projection = Eigen::Matrix2d::Identity();
  bool partial = false;  ///< some direction is unconstrained
};

Constrained ConstrainedDirections(const Eigen::Matrix3d& information, double unconstrained_std) {
  const Eigen::Matrix3d info = 0.5 * (information + information.transpose());
  Eigen::Matrix2d info_t = info.topLeftCorner<2, 2>();
  if (info(2, 2) > 0.0) {
    info_t -= info.topRightCorner<2, 1>() * info.bottomLeftCorner<1, 2>() / info(2, 2);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(info_t);
  const double min_info = 1.0 / (unconstrained_std * unconstrained_std);
  Constrained c;
  for (int k = 0; k < 2; ++k) {
    if (!(es.eigenvalues()(k) >= min_info)) {
      c.projection -= es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
      c.partial = true;
    }
  }
  return c;
}

struct Keyframe {
  NodeId id;
  Pose2 truth;
  double timestamp = 0.0;
  double path = 0.0;  ///< m along the true keyframe poses since the first
};

}  // namespace

namespace {

/// The keyframes with a true pose, in stamp order, each with the true path up to it.
std::vector<Keyframe> TrueKeyframes(const PoseGraph& graph,
                                    const std::function<std::optional<Pose2>(NodeId)>& truth_at) {
  std::vector<Keyframe> keyframes;
  for (const Node& n : graph.nodes()) {
    if (const auto p = truth_at(n.id)) keyframes.push_back({n.id, *p, n.timestamp});
  }
  std::stable_sort(keyframes.begin(), keyframes.end(),
                   [](const Keyframe& a, const Keyframe& b) { return a.timestamp < b.timestamp; });
  for (std::size_t k = 1; k < keyframes.size(); ++k) {
    const Pose2 step = keyframes[k - 1].truth.between(keyframes[k].truth);
    keyframes[k].path = keyframes[k - 1].path + step.translation().norm();
  }
  return keyframes;
}

/// Precision: each loop closure against the true relative pose in the directions it
/// constrains. Returns, per keyframe (in `keyframes`' order), whether a correct closure ends
/// there (its later keyframe), for recall.
std::vector<bool> ScoreClosures(const PoseGraph& graph, const std::vector<Keyframe>& keyframes,
                                const std::function<std::optional<Pose2>(NodeId)>& truth_at,
                                const LoopClosureQualityOptions& options, LoopClosureQuality& q) {
  std::unordered_map<NodeId, std::size_t> position;
  for (std::size_t k = 0; k < keyframes.size(); ++k) position[keyframes[k].id] = k;
  std::vector<bool> closed(keyframes.size(), false);
  for (const Edge& e : graph.edges()) {
    if (e.kind != EdgeKind::kLoopClosure) continue;
    ++q.closures;
    const Constrained c = ConstrainedDirections(e.information, options.unconstrained_std);
    q.partial += c.partial;
    const std::optional<Pose2> a = truth_at(e.from), b = truth_at(e.to);
    if (!a || !b) continue;
    ++q.scored;
    // The back end's edge error at the true poses, in the frame the information refers to.
    const Eigen::Vector3d err = e.measurement.between(a->between(*b)).vector();
    const double translation = (c.projection * err.head<2>()).norm();
    const double rotation = std::abs(err.z());
    if (translation <= options.max_translation_error && rotation <= options.max_rotation_error) {
      ++q.correct;
      closed[std::max(position.at(e.from), position.at(e.to))] = true;
    } else {
      q.incorrect.push_back({e.from, e.to, translation, rotation, c.partial});
    }
  }
  q.unscored = q.closures - q.scored;
  q.precision = Ratio(q.correct, q.scored);
  return closed;
}

/// Recall: R(j) for every keyframe, then runs of revisiting keyframes sharing an earlier one.
void ScoreRecall(const std::vector<Keyframe>& keyframes, const std::vector<bool>& closed,
                 const LoopClosureQualityOptions& options, LoopClosureQuality& q) {
  const auto window = static_cast<std::size_t>(std::max(0, options.recall_window));
  std::vector<std::size_t> previous;  // R(j - 1), ascending
  bool revisit_recalled = false;      // the current revisit has a recalled keyframe
  for (std::size_t j = 0; j < keyframes.size(); ++j) {
    std::vector<std::size_t> revisited;
    for (std::size_t i = 0; i < j; ++i) {
      if (keyframes[j].path - keyframes[i].path < options.min_path_distance) break;
      const Pose2 d = keyframes[i].truth.between(keyframes[j].truth);
      if (d.translation().norm() <= options.revisit_radius &&
          std::abs(d.theta()) <= options.revisit_max_angle) {
        revisited.push_back(i);
      }
    }
    if (revisited.empty()) {
      previous.clear();
      continue;
    }
    ++q.revisit_keyframes;
    bool recalled = false;
    const std::size_t last = std::min(j + window, keyframes.size() - 1);
    for (std::size_t k = j > window ? j - window : 0; k <= last; ++k)
      recalled = recalled || closed[k];
    q.recalled_keyframes += recalled;
    std::vector<std::size_t> shared;
    std::set_intersection(previous.begin(), previous.end(), revisited.begin(), revisited.end(),
                          std::back_inserter(shared));
    if (shared.empty()) {  // a new revisit
      ++q.revisits;
      revisit_recalled = false;
    }
    if (recalled && !revisit_recalled) ++q.recalled_revisits;
    revisit_recalled = revisit_recalled || recalled;
    previous = std::move(revisited);
  }
  q.keyframe_recall = Ratio(q.recalled_keyframes, q.revisit_keyframes);
  q.revisit_recall = Ratio(q.recalled_revisits, q.revisits);
}

}  // namespace

LoopClosureQuality EvaluateLoopClosures(const PoseGraph& graph, const Trajectory& ground_truth,
                                        const LoopClosureQualityOptions& options) {
  const PoseLookup truth(ground_truth);
  const std::function<std::optional<Pose2>(NodeId)> truth_at = [&](NodeId id) {
    return truth.At(graph.node(id).timestamp, options.max_gap_s);
  };
  const std::vector<Keyframe> keyframes = TrueKeyframes(graph, truth_at);
  LoopClosureQuality q;
  const std::vector<bool> closed = ScoreClosures(graph, keyframes, truth_at, options, q);
  ScoreRecall(keyframes, closed, options, q);
  return q;
}

std::ostream& operator<<(std::ostream& os, const LoopClosureQuality& q) {
  return os << q.correct << "/" << q.scored << " correct (precision " << q.precision << ", "
            << q.partial << " partial, " << q.unscored << " unscored), keyframe recall "
            << q.keyframe_recall << " (" << q.recalled_keyframes << "/" << q.revisit_keyframes
            << "), revisit recall " << q.revisit_recall << " (" << q.recalled_revisits << "/"
            << q.revisits << ")";
}

}  // namespace slam2d
