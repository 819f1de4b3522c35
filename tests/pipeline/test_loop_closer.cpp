// SPDX-License-Identifier: MIT
// Loop closure and the refinement after it, on a drifted loop through the room world whose
// true relative poses are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "loop_closer.h"
#include "loop_match.h"
#include "refiner.h"
#include "stage_world.h"
#include "submap_cache.h"

namespace slam2d::pipeline {
namespace {

/// A loop around the room's middle, 0.25 m between keyframes: (1.5, 3) -> (5, 3) -> (5, 4.5)
/// -> (1.5, 4.5) -> (1.5, 3.1), heading along the way.
std::vector<Pose2> LoopPath() {
  const std::vector<Eigen::Vector2d> corners = {
      {1.5, 3.0}, {5.0, 3.0}, {5.0, 4.5}, {1.5, 4.5}, {1.5, 3.1}};
  std::vector<Pose2> path;
  for (std::size_t c = 0; c + 1 < corners.size(); ++c) {
    const Eigen::Vector2d d = corners[c + 1] - corners[c];
    const int steps = static_cast<int>(std::round(d.norm() / 0.25));
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector2d p = corners[c] + d * (static_cast<double>(s) / steps);
      path.emplace_back(p.x(), p.y(), std::atan2(d.y(), d.x()));
    }
  }
  path.emplace_back(corners.back().x(), corners.back().y(), -M_PI / 2);
  return path;
}

/// The loop's keyframes placed with a drift that grows along it, up to `scale` times (0.25 m,
/// 0.12 m, 0.04 rad), chained with `information` per edge.
KeyframeGraph DriftedLoop(const PipelineConfig& config, const std::vector<Pose2>& truth,
                          double scale = 1.0, double information = 1e3) {
  KeyframeGraph graph(config);
  const testing::World world = testing::RoomWorld();
  const double n = static_cast<double>(truth.size() - 1);
  double path = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) path += (truth[k].translation() - truth[k - 1].translation()).norm();
    const double f = static_cast<double>(k) / n;
    const Pose2 placed = Pose2(0.25 * scale * f, 0.12 * scale * f, 0.04 * scale * f) * truth[k];
    KeyframeInput in = RoomKeyframe(world, truth[k], placed, k, path, config);
    in.match_information = Eigen::Matrix3d::Identity() * information;  // a loose chain
    graph.Add(std::move(in));
  }
  return graph;
}

struct Verdicts : PipelineObserver {
  std::vector<LoopCandidateEvent> events;
  void OnLoopCandidate(const LoopCandidateEvent& e) override { events.push_back(e); }
};

void ExpectTrueRelativePose(const Edge& e, const std::vector<Pose2>& truth) {
  const Pose2 want = truth[static_cast<std::size_t>(e.from.value)].between(
      truth[static_cast<std::size_t>(e.to.value)]);
  const Pose2 err = want.between(e.measurement);
  EXPECT_LT(err.translation().norm(), 0.02) << e.from << "-" << e.to;
  EXPECT_LT(std::abs(err.theta()), 0.005) << e.from << "-" << e.to;
}

TEST(LoopCloser, ClosesADriftedLoopAtTheTrueRelativePose) {
  const PipelineConfig config;
  const std::vector<Pose2> truth = LoopPath();
  KeyframeGraph graph = DriftedLoop(config, truth);
  LoopCloser closer(config);
  Verdicts seen;
  ASSERT_TRUE(closer.Search(graph, 0.0, &seen));
  ASSERT_GE(graph.closures().size(), 1u);
  const std::vector<Edge>& edges = graph.graph().edges();
  for (std::size_t i = edges.size() - graph.closures().size(); i < edges.size(); ++i) {
    EXPECT_EQ(edges[i].kind, EdgeKind::kLoopClosure);
    EXPECT_EQ(edges[i].to.value, static_cast<std::int64_t>(graph.newest()));
    ExpectTrueRelativePose(edges[i], truth);
  }
  // The estimate was off by the drift (0.25 m from the loop's start); the closures correct it.
  double drift = 0.0;
  for (std::size_t i = edges.size() - graph.closures().size(); i < edges.size(); ++i) {
    const auto from = static_cast<std::size_t>(edges[i].from.value);
    const auto to = static_cast<std::size_t>(edges[i].to.value);
    const Pose2 error =
        truth[from].between(truth[to]).between(graph.pose(from).between(graph.pose(to)));
    drift = std::max(drift, error.translation().norm());
  }
  EXPECT_GT(drift, 0.2);
  // One event per candidate verified, with the verdicts the counts tell.
  ASSERT_EQ(seen.events.size(), closer.counts().candidates);
  EXPECT_EQ(closer.counts().accepted, graph.closures().size());
  EXPECT_EQ(seen.events.back().verdict, LoopVerdict::kAccepted);
  EXPECT_TRUE(seen.events.back().searched);  // the drift is beyond ICP-only verification
  EXPECT_GT(seen.events.back().linear_window, 0.25);
}

TEST(LoopCloser, ACorrectionBeyondContextCorrectionIsConfirmedByTheContextWhateverTheWindow) {
  // A loop drifted 0.7 m by its end, its chain loose enough for a search window of 1-3 m:
  // narrower than context_window, so only the correction calls the context check. The context
  // is made to disagree with every closure (an agreement of 1 um), so a closure it checks is
  // turned down and one it does not check is kept.
  PipelineConfig config;
  config.loop_closure.context_agreement = 1e-6;
  const std::vector<Pose2> truth = LoopPath();
  const auto search = [&](double context_correction) {
    config.loop_closure.context_correction = context_correction;
    KeyframeGraph graph = DriftedLoop(config, truth, 2.5, 1e2);
    LoopCloser closer(config);
    Verdicts seen;
    closer.Search(graph, 0.0, &seen);
    return std::make_pair(closer.counts(), seen.events);
  };
  const auto [unchecked, events] = search(100.0);
  ASSERT_GE(unchecked.accepted, 1u);
  std::size_t large = 0;
  for (const LoopCandidateEvent& e : events) {
    if (e.verdict != LoopVerdict::kAccepted) continue;
    EXPECT_GT(e.linear_window, 0.5);
    EXPECT_LT(e.linear_window, config.loop_closure.context_window);
    large += e.correction.head<2>().norm() > 0.5;
  }
  ASSERT_GE(large, 1u);
  EXPECT_EQ(unchecked.rejected_context, 0u);
  // The same candidates (the graph is re-optimised after the search, not during it), now
  // with the check: the closures that corrected the estimate by over 0.5 m are turned down.
  const LoopClosureCounts checked = search(0.5).first;
  EXPECT_EQ(checked.rejected_context, large);
  EXPECT_EQ(checked.accepted, unchecked.accepted - large);
}

TEST(LoopCloser, DoesNothingWhenOff) {
  PipelineConfig config;
  config.loop_closure.enabled = false;
  KeyframeGraph graph = DriftedLoop(config, LoopPath());
  LoopCloser closer(config);
  EXPECT_FALSE(closer.Search(graph, 0.0, nullptr));
  EXPECT_EQ(closer.counts().candidates, 0u);
}

TEST(LoopCloser, RejectsACandidateThatIsNotThePlace) {
  // The newest keyframe's scan is of another place (the room seen from its far corner) while
  // the graph puts it at the loop's start: nothing may be accepted.
  const PipelineConfig config;
  std::vector<Pose2> truth = LoopPath();
  KeyframeGraph graph(config);
  const testing::World world = testing::RoomWorld();
  double path = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) path += (truth[k].translation() - truth[k - 1].translation()).norm();
    const Pose2 seen_from = k + 1 == truth.size() ? Pose2(8.8, 6.5, 2.0) : truth[k];
    graph.Add(RoomKeyframe(world, seen_from, truth[k], k, path, config));
  }
  LoopCloser closer(config);
  EXPECT_FALSE(closer.Search(graph, 0.0, nullptr));
  EXPECT_GT(closer.counts().candidates, 0u);
  EXPECT_TRUE(graph.closures().empty());
}

/// A corridor 2.4 m wide along x from -5 to 45 m, with 1 m door recesses at uneven spacing on
/// both sides (the two sides' doors not opposite).
testing::World DoorCorridor() {
  testing::World w;
  const std::vector<double> doors = {1.0, 4.5, 7.2, 11.0, 13.9, 17.6, 20.3, 24.1, 27.0, 30.8,
                                     33.5, 37.4, 40.1};
  for (const double side : {-1.0, 1.0}) {
    double x = -5.0;
    const double shift = side > 0.0 ? 1.3 : 0.0;
    for (const double d0 : doors) {
      const double d = d0 + shift;
      w.push_back({{x, 1.2 * side}, {d, 1.2 * side}});
      w.push_back({{d, 1.2 * side}, {d, 1.6 * side}});
      w.push_back({{d, 1.6 * side}, {d + 1.0, 1.6 * side}});
      w.push_back({{d + 1.0, 1.6 * side}, {d + 1.0, 1.2 * side}});
      x = d + 1.0;
    }
    w.push_back({{x, 1.2 * side}, {45.0, 1.2 * side}});
  }
  w.push_back({{-5.0, -1.2}, {-5.0, 1.2}});
  w.push_back({{45.0, -1.2}, {45.0, 1.2}});
  return w;
}

/// Down the door corridor from x = 0 to 36 m and back to 20 m, keyframes 0.4 m apart, each
/// seen by a 181-beam, 180-degree laser (what lies ahead of the robot only).
std::vector<Pose2> DownAndBack() {
  std::vector<Pose2> truth;
  for (int i = 0; i <= 90; ++i) truth.emplace_back(0.4 * i, 0.0, 0.0);
  for (int i = 1; i <= 40; ++i) truth.emplace_back(36.0 - 0.4 * i, 0.0, M_PI);
  return truth;
}

/// DownAndBack's keyframes, each placed at its true pose.
KeyframeGraph CorridorGraph(const PipelineConfig& config) {
  const testing::World world = DoorCorridor();
  const std::vector<Pose2> truth = DownAndBack();
  testing::ScanSpec spec;
  spec.beams = 181;
  spec.angle_min = -M_PI / 2;
  spec.angle_increment = M_PI / 180.0;
  KeyframeGraph graph(config);
  double path = 0.0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) path += (truth[k].translation() - truth[k - 1].translation()).norm();
    LaserScan scan = testing::RayCastScan(world, truth[k], spec);
    scan.timestamp = static_cast<double>(k);
    scan.odometry = scan.pose = truth[k];
    KeyframeInput in;
    in.scan_index = k;
    in.timestamp = scan.timestamp;
    in.T_world = truth[k];
    in.points = Preprocess(scan, config.preprocess);
    in.view = MakeRangeView(scan, 1e9);
    in.path_distance = path;
    in.match_information = Eigen::Matrix3d::Identity() * 1e4;
    graph.Add(std::move(in));
  }
  return graph;
}

TEST(ReversePass, IsAPassOverThreeQuartersOfATurnAway) {
  EXPECT_TRUE(ReversePass(Pose2(0.0, 0.0, M_PI)));
  EXPECT_TRUE(ReversePass(Pose2(1.0, 2.0, -0.8 * M_PI)));
  EXPECT_FALSE(ReversePass(Pose2(0.0, 0.0, 0.5 * M_PI + 0.01)));  // round a corner
  EXPECT_FALSE(ReversePass(Pose2(0.0, 0.0, -0.7 * M_PI)));
  EXPECT_FALSE(ReversePass(Pose2()));
}

TEST(CandidateSubmap, APassSeenTheOtherWayRoundReachesBackWhereTheScanLooks) {
  // Coming back down the corridor, the laser sees what the first pass had behind it: the
  // candidate's own keyframe and three neighbours saw only the walls beside them, the ten
  // keyframes before it the 4 m the returning scan sees best.
  PipelineConfig config;
  config.loop_closure.reverse_submap_back = 10;
  const LoopClosureOptions& lc = config.loop_closure;
  const KeyframeGraph graph = CorridorGraph(config);
  const std::vector<Pose2> truth = DownAndBack();
  const std::size_t back = graph.newest(), candidate = 50;  // both at x = 20 m
  ASSERT_NEAR((truth[back].translation() - truth[candidate].translation()).norm(), 0.0, 1e-9);
  ASSERT_TRUE(ReversePass(truth[candidate].between(truth[back])));
  using Range = std::pair<std::size_t, std::size_t>;
  EXPECT_EQ(SubmapRange(graph, candidate, lc), Range(47, 53));
  EXPECT_EQ(SubmapRange(graph, candidate, lc, {.reverse = true}), Range(40, 53));
  // The share of the returning scan's points within 5 cm of the candidate's submap at the truth.
  const Pose2 T_true = truth[candidate].between(truth[back]);
  const auto shared = [&](bool reverse) {
    const KdTree2 submap(
        CandidateSubmap(graph, candidate, lc, config.local_map.voxel_size, {.reverse = reverse}));
    std::size_t near = 0;
    for (const Eigen::Vector2d& p : graph[back].points) {
      near += submap.Nearest(T_true * p, 0.05).has_value();
    }
    return static_cast<double>(near) / static_cast<double>(graph[back].points.size());
  };
  const double beside = shared(false), behind = shared(true);
  EXPECT_LT(beside, 0.5);
  EXPECT_GT(behind, 0.7);
}

TEST(SubmapRange, AWideWindowReachesAsFarAlongTheCandidatesPass) {
  // The keyframes within `reach` metres of path on each side (brute force over the path
  // distances), and never fewer than submap_half_width, nor past the graph's ends.
  PipelineConfig config;
  const LoopClosureOptions& lc = config.loop_closure;
  const KeyframeGraph graph = CorridorGraph(config);
  using Range = std::pair<std::size_t, std::size_t>;
  const auto within = [&](std::size_t center, double reach) {
    const auto w = static_cast<std::size_t>(lc.submap_half_width);
    Range r(center > w ? center - w : 0, std::min(graph.size() - 1, center + w));
    for (std::size_t k = 0; k < graph.size(); ++k) {
      if (std::abs(graph[k].path_distance - graph[center].path_distance) <= reach) {
        r.first = std::min(r.first, k);
        r.second = std::max(r.second, k);
      }
    }
    return r;
  };
  EXPECT_EQ(SubmapRange(graph, 50, lc), Range(47, 53));
  EXPECT_EQ(SubmapRange(graph, 50, lc, {.reach = 1.0}), Range(47, 53));  // 3 keyframes: 1.2 m
  for (const std::size_t center : {2ul, 50ul, 128ul}) {
    for (const double reach : {2.0, 4.1, 12.0}) {
      EXPECT_EQ(SubmapRange(graph, center, lc, {.reach = reach}), within(center, reach))
          << center << " " << reach;
    }
  }
  EXPECT_EQ(SubmapRange(graph, 50, lc, {.reach = 2.0}), Range(45, 55));
  // A pass seen the other way round: ten back, and the reach forward.
  EXPECT_EQ(SubmapRange(graph, 50, lc, {.reverse = true, .reach = 2.0}), Range(40, 55));
}

TEST(SubmapCache, KeepsATargetWhileItsKeyframesStayAndRebuildsItAfterTheyMove) {
  const PipelineConfig config;
  const std::vector<Pose2> truth = LoopPath();
  KeyframeGraph graph = DriftedLoop(config, truth);
  const LoopClosureOptions& lc = config.loop_closure;
  const double voxel = config.local_map.voxel_size;
  SubmapCache cache(lc, voxel, 2);
  const auto same_points = [](const PointCloud2& a, const PointCloud2& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  };
  CandidateTarget& first = cache.Get(graph, 3);
  ASSERT_TRUE(same_points(first.points(), CandidateSubmap(graph, 3, lc, voxel)));
  const LikelihoodGrid& grid = first.grid();
  const LikelihoodGrid want = BuildLikelihoodGrid(CandidateSubmap(graph, 3, lc, voxel), lc.grid);
  EXPECT_EQ(grid.levels, want.levels);
  EXPECT_EQ(grid.origin, want.origin);
  // Asked again with nothing moved: the same target, its grid not built again.
  EXPECT_EQ(&cache.Get(graph, 3), &first);
  EXPECT_EQ(&cache.Get(graph, 3).grid(), &grid);
  // Two more candidates push the least recently used one out of two slots.
  cache.Get(graph, 9);
  cache.Get(graph, 15);
  CandidateTarget& again = cache.Get(graph, 3);
  EXPECT_TRUE(same_points(again.points(), CandidateSubmap(graph, 3, lc, voxel)));
  // A closure moves the keyframes: the target is merged again where they now are.
  LoopCloser closer(config);
  ASSERT_TRUE(closer.Search(graph, 0.0, nullptr));
  const PointCloud2 before = again.points();
  graph.Reoptimize();
  CandidateTarget& moved = cache.Get(graph, 3);
  const PointCloud2 now = CandidateSubmap(graph, 3, lc, voxel);
  EXPECT_FALSE(same_points(before, now));  // the re-optimisation did move them
  EXPECT_TRUE(same_points(moved.points(), now));
}

TEST(FreeSpaceConflict, FewPointsAtTheTruePoseManyAtAShiftedOne) {
  // The loop's keyframes placed at the truth: the last keyframe's points placed by the true
  // relative pose lie on the walls the first keyframe's neighbours saw; shifted by 0.5 m or
  // turned by 5 degrees, many lie where those keyframes saw the room through.
  const PipelineConfig config;
  const std::vector<Pose2> truth = LoopPath();
  KeyframeGraph graph(config);
  const testing::World world = testing::RoomWorld();
  for (std::size_t k = 0; k < truth.size(); ++k) {
    graph.Add(RoomKeyframe(world, truth[k], truth[k], k, 0.25 * static_cast<double>(k), config));
  }
  const LoopClosureOptions& lc = config.loop_closure;
  const std::size_t last = graph.newest();
  const Pose2 T_true = truth[0].between(truth[last]);
  EXPECT_LE(FreeSpaceConflict(graph, 0, last, T_true, lc), 0.01);
  for (const Pose2& wrong : {Pose2(0.5, 0.0, 0.0), Pose2(0.0, 0.5, 0.0), Pose2(0.0, 0.0, 0.09)}) {
    const double conflict = FreeSpaceConflict(graph, 0, last, T_true * wrong, lc);
    EXPECT_GT(conflict, 2.0 * lc.max_free_space_conflict) << wrong.vector().transpose();
  }
}

TEST(RefineClosures, LinksTheNearbyTraversalsOnceTheLoopIsClosed) {
  const PipelineConfig config;
  const std::vector<Pose2> truth = LoopPath();
  KeyframeGraph graph = DriftedLoop(config, truth);
  LoopCloser closer(config);
  ASSERT_TRUE(closer.Search(graph, 0.0, nullptr));
  graph.Reoptimize();
  const Refinement refinement = RefineClosures(
      graph, config.loop_closure, config.loop_icp, config.match_noise, config.local_map.voxel_size);
  const std::vector<RefinedClosure>& found = refinement.closures;
  ASSERT_GE(found.size(), 2u);
  EXPECT_EQ(refinement.rejected_free_space, 0u);
  for (const RefinedClosure& r : found) {
    EXPECT_EQ(r.edge.kind, EdgeKind::kLoopClosure);
    ExpectTrueRelativePose(r.edge, truth);
    // Only pairs within refine_radius in the closed-loop estimate.
    const double d =
        (graph.pose(r.edge.from.value).translation() - graph.pose(r.edge.to.value).translation())
            .norm();
    EXPECT_LE(d, config.loop_closure.refine_radius);
  }
}

}  // namespace
}  // namespace slam2d::pipeline
