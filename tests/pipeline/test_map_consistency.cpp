// SPDX-License-Identifier: MIT
// The map's check of itself against the simulator's exact ground truth: a second lap placed
// off (as a missed or a wrong loop closure leaves it) doubles the walls, and the check must
// flag regions where the true raster says they are doubled; the true placement, and the
// default run of a shipped world, must not be flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "pipeline_test_util.h"
#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/occupancy_grid.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/eval/trajectory_errors.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/pipeline/map_consistency.h"
#include "slam2d/pipeline/slam_pipeline.h"
#include "slam2d/sim/simulator.h"
#include "slam2d/sim/world_raster.h"

namespace slam2d {
namespace {

/// A 30 x 14 m ring corridor, 2.5 m wide, around a solid block with a few pillars against its
/// walls, driven twice around.
sim::World RingWorld() {
  const std::string text =
      "name ring\n"
      "polygon 0 0 30 0 30 14 0 14\n"
      "box 2.5 2.5 27.5 11.5\n"
      "pillar 10 0.3 0.3\npillar 20 13.7 0.3\npillar 0.3 7 0.3\n"
      "start 1.25 1.25 0\n"
      "waypoint 28.75 1.25\nwaypoint 28.75 12.75\nwaypoint 1.25 12.75\nwaypoint 1.25 1.25\n"
      "waypoint 28.75 1.25\nwaypoint 28.75 12.75\nwaypoint 1.25 12.75\nwaypoint 1.25 2.5\n";
  return sim::ParseWorld(text, "ring");
}

struct Placed {
  std::vector<LaserScan> scans;  ///< the keyframes' scans
  std::vector<Pose2> truth;      ///< where they were taken
  std::vector<RangeView> views;
};

/// Keyframes of the simulated tour: a scan 0.25 m or 0.25 rad from the previous keyframe;
/// `follower`: a person walks with the robot, 1.2 m ahead and 0.7 m to its left.
Placed SimulateRing(const sim::World& world, bool follower = false) {
  sim::SimulationOptions options;
  options.lidar.follower = follower;
  options.lidar.follower_offset = {1.2, 0.7};
  options.motion.rate_hz = 5.0;
  options.motion.max_speed = 1.0;
  const sim::SimulationResult sim = sim::Simulate(world, options);
  Placed out;
  for (std::size_t i = 0; i < sim.scans.size(); ++i) {
    const Pose2 T = sim.ground_truth[i].pose;
    if (!out.truth.empty()) {
      const Pose2 d = out.truth.back().between(T);
      if (d.translation().norm() < 0.25 && std::abs(d.theta()) < 0.25) continue;
    }
    out.scans.push_back(sim.scans[i]);
    out.truth.push_back(T);
    out.views.push_back(MakeRangeView(sim.scans[i], 1e9));
  }
  return out;
}

std::vector<ConsistencyKeyframe> Keyframes(const Placed& p, const std::vector<Pose2>& poses) {
  std::vector<ConsistencyKeyframe> k;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    k.push_back({p.scans[i].timestamp, poses[i], &p.views[i]});
  }
  return k;
}

/// Whether the true raster has a wall within 0.1 m of world point q.
bool TrueWallNear(const MapImage& gt, const Eigen::Vector2d& q) {
  for (int dy = -2; dy <= 2; ++dy) {
    for (int dx = -2; dx <= 2; ++dx) {
      const int c = static_cast<int>(std::floor((q.x() - gt.origin.x()) / gt.resolution)) + dx;
      const int r = static_cast<int>(std::floor((q.y() - gt.origin.y()) / gt.resolution)) + dy;
      if (c >= 0 && r >= 0 && c < gt.width && r < gt.height && gt.at(c, r) >= 65) return true;
    }
  }
  return false;
}

/// The wall cells each lap puts where the true raster has no wall within 0.1 m: the copies of
/// walls a misplaced lap draws (built lap by lap, since in a map of both laps one lap's beams
/// may clear the other's copy). `laps[i]`: the lap of keyframe i.
std::vector<Eigen::Vector2d> DoubledWalls(const sim::World& world, const Placed& p,
                                          const std::vector<Pose2>& poses,
                                          const std::vector<int>& laps) {
  const MapImage gt = sim::RasterizeWorld(world);
  std::vector<Eigen::Vector2d> doubled;
  for (int lap = 0; lap <= laps.back(); ++lap) {
    std::vector<PosedScan> posed;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (laps[i] == lap) posed.push_back({poses[i], p.scans[i]});
    }
    const MapImage map = BuildOccupancyGrid(posed).ToMapImage();
    for (int r = 0; r < map.height; ++r) {
      for (int c = 0; c < map.width; ++c) {
        if (map.at(c, r) < 65) continue;
        const Eigen::Vector2d q = map.origin + Eigen::Vector2d(c + 0.5, r + 0.5) * map.resolution;
        if (!TrueWallNear(gt, q)) doubled.push_back(q);
      }
    }
  }
  return doubled;
}

/// Lap 0 up to 80 m of path (one lap is 78 m), lap 1 after.
std::vector<int> Laps(const Placed& p) {
  std::vector<int> laps{0};
  double path = 0.0;
  for (std::size_t i = 1; i < p.truth.size(); ++i) {
    path += (p.truth[i].translation() - p.truth[i - 1].translation()).norm();
    laps.push_back(path > 80.0 ? 1 : 0);
  }
  return laps;
}

double NearestDistance(const Eigen::Vector2d& q, const std::vector<Eigen::Vector2d>& set) {
  double best = 1e18;
  for (const Eigen::Vector2d& s : set) best = std::min(best, (s - q).squaredNorm());
  return std::sqrt(best);
}

TEST(MapConsistency, TrueMapIsNotFlagged) {
  const sim::World world = RingWorld();
  const Placed p = SimulateRing(world);
  ASSERT_GT(p.truth.size(), 400u);
  const MapConsistency check = CheckMapConsistency(Keyframes(p, p.truth), {});
  EXPECT_TRUE(check.regions.empty()) << check.regions.size() << " regions";
  EXPECT_GT(check.tested, 10000u);  // the second lap saw the first lap's walls
  EXPECT_EQ(check.score, 1.0);
  EXPECT_TRUE(DoubledWalls(world, p, p.truth, Laps(p)).empty());
}

/// A person walking with the robot is hit at every keyframe where the other lap saw through,
/// but never twice in one place by the robot's own traversal: not a structure.
TEST(MapConsistency, PersonWalkingWithTheRobotIsNotFlagged) {
  const sim::World world = RingWorld();
  const Placed p = SimulateRing(world, true);
  const MapConsistency check = CheckMapConsistency(Keyframes(p, p.truth), {});
  EXPECT_TRUE(check.regions.empty()) << check.regions.size() << " regions";
  // The other lap's views see through the person at nearly every keyframe (34,200 endpoints
  // tested, against 17,267 without the person); the robot's own keyframes 2 back or on do
  // not hit the person there, so almost none is contradicted (21 measured 2026-12-20).
  EXPECT_LT(static_cast<double>(check.contradicted), 0.01 * static_cast<double>(check.tested));
}

/// The second lap placed 0.6 m off in x and y and turned 1 degree, as a missed loop closure
/// leaves it. Either copy of a doubled wall may be the one contradicted (the true one, seen
/// through by the lap placed off, or the copy, seen through by the lap placed right): the
/// regions must lie within 1.5 m (the lap moves a wall by at most 1.2 m: 0.85 m of offset
/// and 0.5 m of turn at 30 m) of a wall cell the true raster does not have, and come within
/// 1.5 m of most of those cells.
TEST(MapConsistency, SecondLapPlacedOffIsFlaggedWhereWallsAreDoubled) {
  const sim::World world = RingWorld();
  const Placed p = SimulateRing(world);
  const Pose2 T_off(0.6, 0.6, std::numbers::pi / 180.0);
  const std::vector<int> laps = Laps(p);
  std::vector<Pose2> poses = p.truth;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (laps[i] == 1) poses[i] = T_off * p.truth[i];
  }
  const std::vector<Eigen::Vector2d> doubled = DoubledWalls(world, p, poses, laps);
  ASSERT_GT(doubled.size(), 500u);
  const MapConsistency check = CheckMapConsistency(Keyframes(p, poses), {});
  ASSERT_FALSE(check.regions.empty());
  EXPECT_LT(check.score, 0.99);
  std::size_t in_regions = 0, on_doubled = 0;
  std::vector<Eigen::Vector2d> flagged;
  for (const ContradictedPoint& c : check.points) {
    if (c.region < 0) continue;
    ++in_regions;
    flagged.push_back(c.p);
    on_doubled += NearestDistance(c.p, doubled) <= 1.5;
  }
  EXPECT_GT(static_cast<double>(on_doubled), 0.95 * static_cast<double>(in_regions))
      << on_doubled << " of " << in_regions << " flagged endpoints near a doubled wall";
  std::size_t covered = 0;
  for (const Eigen::Vector2d& q : doubled) covered += NearestDistance(q, flagged) <= 1.5;
  EXPECT_GT(static_cast<double>(covered), 0.8 * static_cast<double>(doubled.size()))
      << covered << " of " << doubled.size() << " doubled cells covered";
  for (const InconsistentRegion& r : check.regions) {
    EXPECT_GE(r.length, MapConsistencyOptions{}.min_length);
    EXPECT_GE(r.traversals, 2u);
    EXPECT_GE(r.keyframes.size(), 10u);
    EXPECT_GE(r.viewers.size(), 10u);
  }
}

/// The shipped corridor: with loop closure off the way back is placed beside the way out and
/// the check flags it where, the estimate aligned to the ground truth, no true wall is (the
/// walls drawn twice); the default run closes the loops and is not flagged.
TEST(MapConsistency, ShippedCorridorFlaggedOnlyWithoutLoopClosure) {
  const auto dir = testing::SourcePath("data/corridor");
  std::vector<LaserScan> scans;
  CarmenReader reader((dir / "log.clf.gz").string());
  while (auto record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) scans.push_back(*scan);
  }
  const Trajectory gt = ReadTum((dir / "groundtruth.tum").string());
  const MapImage raster = ReadMapYaml((dir / "groundtruth_map.yaml").string());
  struct Run {
    MapConsistency check;
    Pose2 T_gt_est;
  };
  const auto run = [&](const PipelineConfig& config) {
    SlamPipeline pipeline(config);
    for (const LaserScan& s : scans) pipeline.AddScan(s);
    pipeline.Finish();
    return Run{pipeline.map_consistency(), ComputeAte(pipeline.trajectory(), gt, {}).T_gt_est};
  };
  EXPECT_TRUE(run(DefaultPipelineConfig()).check.regions.empty());
  PipelineConfig off = DefaultPipelineConfig();
  off.loop_closure.enabled = false;
  const Run broken = run(off);
  ASSERT_FALSE(broken.check.regions.empty());
  std::size_t flagged = 0, off_true_walls = 0;
  for (const ContradictedPoint& c : broken.check.points) {
    if (c.region < 0) continue;
    ++flagged;
    off_true_walls += !TrueWallNear(raster, broken.T_gt_est * c.p);
  }
  EXPECT_GT(static_cast<double>(off_true_walls), 0.9 * static_cast<double>(flagged))
      << off_true_walls << " of " << flagged << " flagged endpoints off the true walls";
}

TEST(MapConsistency, KeyframeWithoutViewIsAnError) {
  const ConsistencyKeyframe k{0.0, Pose2(), nullptr};
  EXPECT_THROW(CheckMapConsistency(std::span(&k, 1), {}), Error);
}

}  // namespace
}  // namespace slam2d
