// SPDX-License-Identifier: MIT
// Continuing a session of the simulated office with a second log (another seed, started on
// the far side of the tour), scored against the simulator's exact truth.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "slam2d/core/error.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

sim::SimulationResult Log(const sim::World& world, std::uint64_t seed, double start_time,
                          std::size_t max_scans) {
  sim::SimulationOptions o;
  o.seed = seed;
  o.start_time = start_time;
  o.max_scans = max_scans;
  return sim::Simulate(world, o);
}

TEST(SessionResume, ASecondLogContinuesTheMapInItsFrameWithRightClosuresToIt) {
  const sim::World office = sim::BuiltinWorld("office");
  const sim::SimulationResult a = Log(office, 1, 1e8, 2000);
  SlamPipeline first;
  for (const LaserScan& s : a.scans) first.AddScan(s);
  first.Finish();
  const Session session = first.MakeSession();
  // The session's map frame in the world: where its first keyframe's truth is.
  const SessionKeyframe& k0 = session.keyframes.front();
  const Pose2 T_world_map = a.ground_truth[k0.scan_index].pose * k0.pose.inverse();

  // The second log starts where a localisation would put it: the truth, off by 3 cm, 0.5 deg.
  const sim::SimulationResult b = Log(sim::TourFrom(office, 18), 7, 2e8, 1500);
  const Pose2 start = T_world_map.inverse() * b.ground_truth.front().pose * Pose2(0.03, -0.02, 0.009);
  SlamPipeline second;
  second.Resume(session, start);
  for (const LaserScan& s : b.scans) second.AddScan(s);
  second.Finish();
  EXPECT_THROW(second.Resume(session, start), Error);

  const std::size_t n_old = session.keyframes.size();
  EXPECT_EQ(second.resumed_keyframes(), n_old);
  const PoseGraph& g = second.graph();
  ASSERT_GT(g.numNodes(), n_old + 100);
  EXPECT_EQ(g.ConnectedComponents().size(), 1u);
  const Session continued = second.MakeSession();
  EXPECT_EQ(continued.keyframes.size(), g.numNodes());

  // Each fully observed loop closure of the second run, to the session's keyframes too,
  // measures the true relative pose.
  const auto truth_of = [&](NodeId id) {
    const auto k = static_cast<std::size_t>(id.value);
    return k < n_old ? a.ground_truth[session.keyframes[k].scan_index].pose
                     : b.ground_truth[second.keyframe_scan_index(k)].pose;
  };
  std::size_t to_session = 0, checked = 0;
  for (const Edge& e : g.edges()) {
    if (e.kind != EdgeKind::kLoopClosure || static_cast<std::size_t>(e.to.value) < n_old) continue;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(e.information);
    if (es.eigenvalues().minCoeff() < 1.0) continue;  // partial: one direction unobserved
    to_session += static_cast<std::size_t>(e.from.value) < n_old;
    ++checked;
    const Pose2 err = truth_of(e.from).between(truth_of(e.to)).between(e.measurement);
    EXPECT_LT(err.translation().norm(), 0.1) << e.from << " " << e.to;
    EXPECT_LT(std::abs(NormalizeAngle(err.theta())), 0.02) << e.from << " " << e.to;
  }
  EXPECT_GE(to_session, 20u);
  EXPECT_GE(checked, to_session);

  // The second log's trajectory, in the session's frame, against the truth unaligned: within
  // the start's own error (3.6 cm), not drifting off the map. Tied to the map by closures, it
  // follows the map's own error in that frame too (the first run's, unaligned: 1.1 cm).
  const Trajectory t = second.trajectory();
  ASSERT_EQ(t.size(), b.scans.size());
  double sq = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    sq += ((T_world_map * t[i].pose).translation() - b.ground_truth[i].pose.translation())
              .squaredNorm();
  }
  EXPECT_LT(std::sqrt(sq / static_cast<double>(t.size())), std::hypot(0.03, 0.02));
}

}  // namespace
}  // namespace slam2d
