// SPDX-License-Identifier: MIT
// Merging two sessions of the simulated office mapped by slam2d's pipeline from different
// starts (different seeds, B starting on the far side of the tour), scored against the
// simulator's exact truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "slam2d/core/error.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/pipeline/session_merge.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

struct Mapped {
  sim::SimulationResult log;
  Session session;
};

Mapped MapOf(const sim::World& world, std::uint64_t seed, double start_time,
             std::size_t max_scans) {
  sim::SimulationOptions o;
  o.seed = seed;
  o.start_time = start_time;
  o.max_scans = max_scans;
  Mapped m;
  m.log = sim::Simulate(world, o);
  SlamPipeline pipeline;
  for (const LaserScan& s : m.log.scans) pipeline.AddScan(s);
  pipeline.Finish();
  m.session = pipeline.MakeSession();
  return m;
}

/// The truth at a keyframe of `m`: T_world_robot at its scan.
Pose2 TruthAt(const Mapped& m, const SessionKeyframe& k) {
  return m.log.ground_truth[k.scan_index].pose;
}

/// The keyframes [first, last) of `s` as a trajectory, and the truth at each.
void KeyframesAndTruth(const Session& s, std::size_t first, std::size_t last, const Mapped& m,
                       Trajectory& estimate, Trajectory& truth) {
  for (std::size_t k = first; k < last; ++k) {
    estimate.push_back({s.keyframes[k].timestamp, s.keyframes[k].pose});
    truth.push_back({s.keyframes[k].timestamp, TruthAt(m, s.keyframes[k])});
  }
}

double AteOf(const Trajectory& estimate, const Trajectory& truth) {
  return ComputeAte(estimate, truth).translation.rmse;
}

/// B's map frame in A's, from the truth: each map frame is where its first keyframe's pose
/// puts the truth of that keyframe.
Pose2 TrueAlignment(const Mapped& a, const Mapped& b) {
  const SessionKeyframe& ka = a.session.keyframes.front();
  const SessionKeyframe& kb = b.session.keyframes.front();
  const Pose2 T_world_mapa = TruthAt(a, ka) * ka.pose.inverse();
  const Pose2 T_world_mapb = TruthAt(b, kb) * kb.pose.inverse();
  return T_world_mapa.inverse() * T_world_mapb;
}

TEST(SessionMerge, TwoOfficeToursFromUnknownStartsMergeWithEveryClosureRight) {
  const sim::World office = sim::BuiltinWorld("office");
  const Mapped a = MapOf(office, 1, 1e8, 2000);
  const Mapped b = MapOf(sim::TourFrom(office, 18), 7, 2e8, 1500);
  const SessionMerge m = MergeSessions(a.session, b.session);
  const std::size_t na = a.session.keyframes.size(), nb = b.session.keyframes.size();
  ASSERT_EQ(m.merged.keyframes.size(), na + nb);
  EXPECT_EQ(m.merged.edges.size(), a.session.edges.size() + b.session.edges.size() + m.closures.size());
  EXPECT_GE(m.agreeing, 3u);

  // The alignment from the global placements, against the truth's.
  const Pose2 e = TrueAlignment(a, b).between(m.T_a_b);
  EXPECT_LT(e.translation().norm(), 0.3);
  EXPECT_LT(std::abs(NormalizeAngle(e.theta())), 0.05);

  // Every inter-session closure measures the true relative pose of its two keyframes.
  ASSERT_GE(m.closures.size(), 20u);
  for (const InterSessionClosure& c : m.closures) {
    const SessionKeyframe& ka = a.session.keyframes[static_cast<std::size_t>(c.a.value)];
    const SessionKeyframe& kb =
        b.session.keyframes[static_cast<std::size_t>(c.b.value - m.b_id_offset)];
    const Pose2 err = TruthAt(a, ka).between(TruthAt(b, kb)).between(c.measured);
    EXPECT_LT(err.translation().norm(), 0.1) << c.a << " " << c.b;
    EXPECT_LT(std::abs(NormalizeAngle(err.theta())), 0.02) << c.a << " " << c.b;
  }

  // Both tours in one frame, against the truth, within 1.5x of each session alone.
  Trajectory merged, merged_truth, alone, alone_truth;
  KeyframesAndTruth(m.merged, 0, na, a, merged, merged_truth);
  KeyframesAndTruth(m.merged, na, na + nb, b, merged, merged_truth);
  KeyframesAndTruth(a.session, 0, na, a, alone, alone_truth);
  const double ate_a = AteOf(alone, alone_truth);
  alone.clear();
  alone_truth.clear();
  KeyframesAndTruth(b.session, 0, nb, b, alone, alone_truth);
  const double ate_b = AteOf(alone, alone_truth);
  const double ate = AteOf(merged, merged_truth);
  EXPECT_LE(ate, 1.5 * std::max(ate_a, ate_b)) << ate_a << " " << ate_b;
  EXPECT_LT(ate, 0.05);
}

TEST(SessionMerge, ASessionOfAnotherBuildingOrLaserIsRefused) {
  const Mapped a = MapOf(sim::BuiltinWorld("office"), 1, 1e8, 600);
  const Mapped other = MapOf(sim::BuiltinWorld("corridor"), 2, 2e8, 600);
  try {
    MergeSessions(a.session, other.session);
    FAIL() << "merged a session of another building";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not overlap"), std::string::npos) << e.what();
  }
  Session narrower = a.session;
  narrower.laser.beams -= 1;
  try {
    MergeSessions(a.session, narrower);
    FAIL() << "merged a session of another laser";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different lasers"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slam2d
