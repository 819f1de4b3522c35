// SPDX-License-Identifier: MIT
// Tracking against the local map in the room world, with exact ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "local_map.h"
#include "stage_world.h"
#include "tracker.h"

namespace slam2d::pipeline {
namespace {

/// The robot's true path: across the room and turning.
Pose2 TruePose(int i) { return Pose2(2.0 + 0.05 * i, 3.0 + 0.01 * i, 0.2 + 0.01 * i); }

/// Odometry that reports 5 % more motion than the truth and turns 2 % less.
Pose2 BiasedOdometry(int i) {
  const Pose2 d = TruePose(0).between(TruePose(i));
  return TruePose(0) * Pose2(1.05 * d.x(), 1.05 * d.y(), 0.98 * d.theta());
}

/// A scan holding only odometry's reading at `stamp`, to start a tracker from.
LaserScan OdometryOnly(const Pose2& odometry, double stamp = 0.0) {
  LaserScan s;
  s.odometry = odometry;
  s.timestamp = stamp;
  return s;
}

struct Recorder : PipelineObserver {
  int matches = 0;
  std::size_t moved = 0;
  void OnTrackingMatch(const TrackingMatchEvent& e) override { matches += e.usable; }
  void OnMovedPoints(double, const PointCloud2& p) override { moved += p.size(); }
};

TEST(Tracker, CorrectsBiasedOdometryAgainstTheLocalMap) {
  const PipelineConfig config;
  const testing::World world = testing::RoomWorld();
  KeyframeGraph graph(config);
  LocalMap map(config);
  Tracker tracker(config);
  tracker.Start(OdometryOnly(BiasedOdometry(0)));
  graph.Add(RoomKeyframe(world, TruePose(0), TruePose(0), 0, 0.0, config));
  map.Rebuild(graph);
  Recorder rec;
  double worst = 0.0, worst_theta = 0.0;
  for (int i = 1; i <= 40; ++i) {
    const LaserScan scan = RoomScan(world, TruePose(i), BiasedOdometry(i), i);
    const TrackedScan t = tracker.Track(scan, Preprocess(scan, config.preprocess), true, map,
                                        static_cast<double>(i), &rec);
    ASSERT_EQ(t.outcome, TrackingOutcome::kMatched) << i;
    ASSERT_TRUE(t.match_information.has_value());
    const Pose2 err = TruePose(i).between(t.T_world);
    worst = std::max(worst, err.translation().norm());
    worst_theta = std::max(worst_theta, std::abs(err.theta()));
    if (i % 5 == 0) {  // a keyframe every 5 scans, at the tracked pose
      KeyframeInput kf =
          RoomKeyframe(world, TruePose(i), t.T_world, i, tracker.path_distance(), config);
      graph.Add(std::move(kf));
      map.Rebuild(graph);
    }
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(worst_theta, 0.005);
  // Odometry alone is 5 % long: 0.1 m off over the 2 m driven; tracking is within 1 cm.
  EXPECT_GT(TruePose(40).between(BiasedOdometry(40)).translation().norm(), 0.09);
  EXPECT_LT(TruePose(40).between(tracker.pose()).translation().norm(), 0.01);
  EXPECT_NEAR(tracker.path_distance(),
              (TruePose(40).translation() - TruePose(0).translation()).norm(), 0.02);
  EXPECT_EQ(rec.matches, 40);
  EXPECT_EQ(rec.moved, 0u);
  EXPECT_EQ(tracker.counts().icp_failures, 0u);
}

TEST(Tracker, LeavesOutWhatTheKeyframesSawThrough) {
  const PipelineConfig config;
  const testing::World world = testing::RoomWorld();
  KeyframeGraph graph(config);
  LocalMap map(config);
  Tracker tracker(config);
  tracker.Start(OdometryOnly(TruePose(4), 4.0));
  for (int k = 0; k < 3; ++k) {
    graph.Add(RoomKeyframe(world, TruePose(2 * k), TruePose(2 * k), 2 * k, 0.1 * k, config));
  }
  map.Rebuild(graph);
  // A person (a 0.3 m box) now stands 1.5 m ahead, where the keyframes saw the far wall.
  testing::World with_person = world;
  const Eigen::Vector2d ahead = TruePose(5) * Eigen::Vector2d(1.5, 0.0);
  testing::AddBox(with_person, ahead.x() - 0.15, ahead.y() - 0.15, ahead.x() + 0.15,
                  ahead.y() + 0.15);
  const LaserScan scan = RoomScan(with_person, TruePose(5), TruePose(5), 5);
  const LaserScan empty = RoomScan(world, TruePose(5), TruePose(5), 5);
  std::size_t on_person = 0;  // beams the box shortened
  for (std::size_t i = 0; i < scan.ranges.size(); ++i)
    on_person += scan.ranges[i] < empty.ranges[i] - 0.5f;
  Recorder rec;
  const TrackedScan t =
      tracker.Track(scan, Preprocess(scan, config.preprocess), true, map, 5.0, &rec);
  ASSERT_EQ(t.outcome, TrackingOutcome::kMatched);
  ASSERT_GT(on_person, 5u);
  // The voxel filter merges some of the person's returns: at least half of them, and nothing
  // else, are left out.
  EXPECT_GE(t.moved_points.size(), on_person / 2);
  EXPECT_LE(t.moved_points.size(), on_person);
  for (const auto& p : t.moved_points) {
    const Eigen::Vector2d w = TruePose(5) * p;
    EXPECT_LT((w - ahead).lpNorm<Eigen::Infinity>(), 0.2) << w.transpose();
  }
  EXPECT_EQ(rec.moved, t.moved_points.size());
  EXPECT_LT(TruePose(5).between(t.T_world).translation().norm(), 0.01);
}

TEST(Tracker, FollowsTheKeyframeTheBackEndMoved) {
  const PipelineConfig config;
  Tracker tracker(config);
  tracker.Start(OdometryOnly(Pose2(1.0, 2.0, 0.5)));
  const Pose2 before(0.5, 1.5, 0.2), after(0.7, 1.1, 0.35);
  tracker.Follow(before, after);
  // The scan keeps its pose relative to the keyframe.
  EXPECT_TRUE(after.between(tracker.pose()).isApprox(before.between(Pose2(1.0, 2.0, 0.5)), 1e-12));
}

TEST(Tracker, PlacesAScanWithoutPointsByOdometry) {
  const PipelineConfig config;
  Tracker tracker(config);
  tracker.Start(OdometryOnly(Pose2(0.0, 0.0, 0.0)));
  LocalMap map(config);
  LaserScan scan;
  scan.odometry = Pose2(0.3, 0.1, 0.05);
  const TrackedScan t = tracker.Track(scan, {}, false, map, 0.1, nullptr);
  EXPECT_EQ(t.outcome, TrackingOutcome::kTooFewPoints);
  EXPECT_TRUE(t.T_world.isApprox(scan.odometry, 1e-12));
  EXPECT_EQ(tracker.counts().icp_failures, 1u);
  EXPECT_NEAR(tracker.path_distance(), std::hypot(0.3, 0.1), 1e-12);
}

/// A path of constant body velocity: 0.06 m and 0.02 rad per step.
Pose2 SteadyPose(double step) {
  return Pose2(2.0, 3.0, 0.2) * Pose2::Exp(step * Eigen::Vector3d(0.06, 0.005, 0.02));
}

TEST(Tracker, TracksALogWithoutOdometryByConstantVelocity) {
  const PipelineConfig config;  // motion_prior.source: auto
  const testing::World world = testing::RoomWorld();
  KeyframeGraph graph(config);
  LocalMap map(config);
  Tracker tracker(config);
  LaserScan first = RoomScan(world, SteadyPose(0), Pose2(), 0.0);
  first.has_odometry = false;
  tracker.Start(first);
  graph.Add(RoomKeyframe(world, SteadyPose(0), Pose2(), 0, 0.0, config));
  map.Rebuild(graph);
  // Truth in the tracking frame, which starts at the first scan (identity odometry).
  auto truth = [](double step) { return SteadyPose(0).between(SteadyPose(step)); };
  double worst = 0.0;
  for (int i = 1; i <= 30; ++i) {
    LaserScan scan = RoomScan(world, SteadyPose(i), Pose2(), 0.2 * i);
    scan.has_odometry = false;
    const TrackedScan t = tracker.Track(scan, Preprocess(scan, config.preprocess), true, map,
                                        0.2 * i, nullptr);
    ASSERT_EQ(t.outcome, TrackingOutcome::kMatched) << i;
    EXPECT_FALSE(t.by_odometry);
    worst = std::max(worst, truth(i).between(t.T_world).translation().norm());
    if (i % 5 == 0) {
      graph.Add(RoomKeyframe(world, SteadyPose(i), t.T_world, i, tracker.path_distance(), config));
      map.Rebuild(graph);
    }
  }
  EXPECT_LT(worst, 0.02);
  EXPECT_EQ(tracker.counts().constant_velocity, 30u);
  // A scan with nothing to match is placed by the prediction alone: one step of the same
  // velocity on, whatever its stamp says.
  LaserScan blind;
  blind.has_odometry = false;
  blind.timestamp = 0.2 * 33;
  const TrackedScan t = tracker.Track(blind, {}, false, map, blind.timestamp, nullptr);
  EXPECT_EQ(t.outcome, TrackingOutcome::kTooFewPoints);
  EXPECT_LT(truth(31).between(t.T_world).translation().norm(), 0.03);
  EXPECT_LT(std::abs(truth(31).between(t.T_world).theta()), 0.005);
}

TEST(Tracker, WithoutOdometryATurnAndAStopAreTracked) {
  const PipelineConfig config;
  const testing::World world = testing::RoomWorld();
  KeyframeGraph graph(config);
  LocalMap map(config);
  Tracker tracker(config);
  LaserScan first = RoomScan(world, SteadyPose(0), Pose2(), 0.0);
  first.has_odometry = false;
  tracker.Start(first);
  graph.Add(RoomKeyframe(world, SteadyPose(0), Pose2(), 0, 0.0, config));
  map.Rebuild(graph);
  // Turning on the spot at 0.3 rad a scan (from standing: the first turn unforeseen), then a
  // dead stop: the prediction runs on by 0.3 rad a scan, which tracking must not follow.
  auto turning = [](double step) { return SteadyPose(0) * Pose2(0.0, 0.0, 0.3 * step); };
  auto truth = [&](double step) { return SteadyPose(0).between(turning(step)); };
  for (int i = 1; i <= 12; ++i) {
    const double step = std::min(i, 6);
    LaserScan scan = RoomScan(world, turning(step), Pose2(), 0.2 * i);
    scan.has_odometry = false;
    const TrackedScan t = tracker.Track(scan, Preprocess(scan, config.preprocess), true, map,
                                        0.2 * i, nullptr);
    ASSERT_EQ(t.outcome, TrackingOutcome::kMatched) << i;
    const Pose2 error = truth(step).between(t.T_world);
    EXPECT_LT(error.translation().norm(), 0.015) << i;
    EXPECT_LT(std::abs(error.theta()), i <= 6 ? 0.01 : 0.002) << i;
    if (i <= 6) {
      graph.Add(RoomKeyframe(world, turning(i), t.T_world, i, tracker.path_distance(), config));
      map.Rebuild(graph);
    }
  }
}

TEST(Tracker, UsesOdometryWhereTheLogHasIt) {
  PipelineConfig config;
  Tracker tracker(config);
  LocalMap map(config);
  tracker.Start(OdometryOnly(Pose2(), 0.0));
  LaserScan scan = OdometryOnly(Pose2(0.3, 0.1, 0.05), 0.1);
  EXPECT_TRUE(tracker.Track(scan, {}, false, map, 0.1, nullptr).by_odometry);
  // Forced constant velocity ignores odometry: the last motion again.
  config.motion_prior.source = MotionPrior::kConstantVelocity;
  Tracker forced(config);
  forced.Start(OdometryOnly(Pose2(), 0.0));
  forced.Track(scan, {}, false, map, 0.1, nullptr);  // no motion yet: stays put
  const TrackedScan t = forced.Track(OdometryOnly(Pose2(5.0, 0.0, 0.0), 0.2), {}, false, map,
                                     0.2, nullptr);
  EXPECT_FALSE(t.by_odometry);
  EXPECT_TRUE(t.T_world.isApprox(Pose2(), 1e-12));
  EXPECT_TRUE(forced.pose().isApprox(Pose2(), 1e-12));
  EXPECT_EQ(forced.counts().constant_velocity, 2u);
}

}  // namespace
}  // namespace slam2d::pipeline
