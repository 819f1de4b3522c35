// SPDX-License-Identifier: MIT
// End-to-end: a simulated run, its files, and how ground truth and odometry score.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "slam2d/core/carmen.h"
#include "slam2d/core/error.h"
#include "slam2d/core/map_image.h"
#include "slam2d/core/relations.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d::sim {
namespace {

struct RelationError {
  double mean_translation = 0, max_translation = 0, mean_rotation = 0, max_rotation = 0;
};

/// Kümmerle et al.'s relation error, computed here independently: for each relation the
/// residual between (p(t1)^-1 p(t2)) and the relation.
RelationError Score(const std::map<double, Pose2>& poses, const std::vector<Relation>& relations) {
  RelationError e;
  for (const Relation& r : relations) {
    const Pose2 est = poses.at(r.t1).inverse() * poses.at(r.t2);
    const double dt = (est.translation() - r.T_1_2.translation()).norm();
    const double dr = std::abs(NormalizeAngle(est.theta() - r.T_1_2.theta()));
    e.mean_translation += dt / relations.size();
    e.mean_rotation += dr / relations.size();
    e.max_translation = std::max(e.max_translation, dt);
    e.max_rotation = std::max(e.max_rotation, dr);
  }
  return e;
}

class OfficeRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    world_ = new World(BuiltinWorld("office"));
    options_ = new SimulationOptions();
    options_->seed = 5;
    result_ = new SimulationResult(Simulate(*world_, *options_));
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("slam2d_sim_test_" + std::to_string(::getpid())));
    WriteSimulation(dir_->string(), *world_, *result_, *options_);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete world_;
    delete options_;
    delete result_;
    delete dir_;
  }
  static World* world_;
  static SimulationOptions* options_;
  static SimulationResult* result_;
  static std::filesystem::path* dir_;
};
World* OfficeRun::world_ = nullptr;
SimulationOptions* OfficeRun::options_ = nullptr;
SimulationResult* OfficeRun::result_ = nullptr;
std::filesystem::path* OfficeRun::dir_ = nullptr;

TEST_F(OfficeRun, HasAFewMinutesOfDataWithLoops) {
  const SimulationStats s = ComputeStats(*result_, options_->lidar.max_range);
  EXPECT_GT(s.scans, 2000u);
  EXPECT_LT(s.scans, 4500u);
  EXPECT_GT(s.path_length, 100.0);
  // "A few %" drift: the odometry end point is off by 0.3-10 % of the path.
  EXPECT_GT(s.final_drift, 0.003 * s.path_length);
  EXPECT_LT(s.final_drift, 0.10 * s.path_length);
  // Loop relations exist: pairs far apart in time.
  int loops = 0;
  for (const Relation& r : result_->relations) loops += r.t2 - r.t1 > 30.0;
  EXPECT_GT(loops, 50);
}

TEST_F(OfficeRun, RobotRespectsItsSpeedAndTurnRateLimits) {
  const Trajectory& gt = result_->ground_truth;
  const double period = 1.0 / options_->motion.rate_hz;
  for (std::size_t k = 1; k < gt.size(); ++k) {
    const Pose2 d = gt[k - 1].pose.between(gt[k].pose);
    ASSERT_LE(d.translation().norm(), options_->motion.max_speed * period + 1e-9) << k;
    ASSERT_LE(std::abs(d.theta()), options_->motion.max_turn_rate * period + 1e-9) << k;
    ASSERT_NEAR(gt[k].timestamp - gt[k - 1].timestamp, period, 2e-6);
  }
}

TEST_F(OfficeRun, RelationsScoreGroundTruthAtZeroAndOdometryClearlyNot) {
  std::map<double, Pose2> truth, odom;
  for (std::size_t k = 0; k < result_->scans.size(); ++k) {
    truth[result_->ground_truth[k].timestamp] = result_->ground_truth[k].pose;
    odom[result_->scans[k].timestamp] = result_->scans[k].odometry;
  }
  const RelationError gt = Score(truth, result_->relations);
  EXPECT_LE(gt.max_translation, 1e-12);
  EXPECT_LE(gt.max_rotation, 1e-12);
  const RelationError od = Score(odom, result_->relations);
  EXPECT_GT(od.mean_translation, 0.01);  // m; mostly short local relations
  EXPECT_GT(od.mean_rotation, 0.003);    // rad
  std::vector<Relation> loops;
  for (const Relation& r : result_->relations) {
    if (r.t2 - r.t1 > 30.0) loops.push_back(r);
  }
  ASSERT_FALSE(loops.empty());
  const RelationError od_loops = Score(odom, loops);
  EXPECT_GT(od_loops.mean_translation, 0.2);  // loop relations span minutes of drift
  EXPECT_GT(od_loops.mean_rotation, 0.02);

  // Through the files: the precision of the text formats (%.9g, %.10g) is the only error.
  std::map<double, Pose2> truth_file;
  for (const StampedPose& p : ReadTum((*dir_ / "groundtruth.tum").string()))
    truth_file[p.timestamp] = p.pose;
  const std::vector<Relation> rel_file = ReadRelations((*dir_ / "relations").string());
  ASSERT_EQ(rel_file.size(), result_->relations.size());
  const RelationError gf = Score(truth_file, rel_file);
  EXPECT_LE(gf.max_translation, 2e-6);
  EXPECT_LE(gf.max_rotation, 2e-6);
}

TEST_F(OfficeRun, CarmenReaderReadsTheLogBack) {
  const std::string log = (*dir_ / "log.clf.gz").string();
  EXPECT_DOUBLE_EQ(InferFlaserMaxRange(log), 30.0);
  CarmenReader reader(log);
  std::size_t scans = 0, odoms = 0;
  while (auto rec = reader.Next()) {
    if (const auto* s = std::get_if<LaserScan>(&*rec)) {
      ASSERT_LT(scans, result_->scans.size());
      const LaserScan& want = result_->scans[scans];
      EXPECT_EQ(s->timestamp, want.timestamp);
      EXPECT_EQ(s->timestamp, result_->ground_truth[scans].timestamp);
      ASSERT_EQ(s->ranges.size(), want.ranges.size());
      EXPECT_NEAR(s->angle_min, want.angle_min, 1e-12);
      EXPECT_NEAR(s->angle_increment, want.angle_increment, 1e-12);
      for (std::size_t i = 0; i < want.ranges.size(); ++i)
        ASSERT_NEAR(s->ranges[i], want.ranges[i], 6e-4);
      EXPECT_TRUE(s->odometry.isApprox(want.odometry, 2e-6));
      ++scans;
    } else if (std::holds_alternative<OdometryRecord>(*rec)) {
      ++odoms;
    }
  }
  EXPECT_EQ(scans, result_->scans.size());
  EXPECT_EQ(odoms, result_->scans.size());
}

TEST_F(OfficeRun, GroundTruthMapMatchesTheWorld) {
  const MapImage map = ReadMapYaml((*dir_ / "groundtruth_map.yaml").string());
  EXPECT_DOUBLE_EQ(map.resolution, 0.05);
  auto cell = [&](double x, double y) {
    return map.at(static_cast<int>(std::floor((x - map.origin.x()) / map.resolution)),
                  static_cast<int>(std::floor((y - map.origin.y()) / map.resolution)));
  };
  EXPECT_EQ(cell(1.0, 1.0), 0);       // corridor: free
  EXPECT_EQ(cell(4.2, 5.5), 0);       // room A1 through its door: free
  EXPECT_EQ(cell(12.01, 0.01), 100);  // the outer wall y = 0
  EXPECT_EQ(cell(-0.5, 5.0), -1);     // outside the building
  EXPECT_EQ(cell(3.0, 7.2), -1);      // inside the desk (solid)
  // Every ground-truth pose is in free space.
  for (const StampedPose& p : result_->ground_truth) ASSERT_EQ(cell(p.pose.x(), p.pose.y()), 0);
}

TEST(Simulation, SameSeedSameBytesOtherSeedOtherNoise) {
  const World w = BuiltinWorld("corridor");
  SimulationOptions o;
  o.max_scans = 300;
  const std::string a = FormatCarmenLog(Simulate(w, o), DescribeSimulation("corridor", o));
  const std::string b = FormatCarmenLog(Simulate(w, o), DescribeSimulation("corridor", o));
  EXPECT_EQ(a, b);
  EXPECT_EQ(GzipCompress(a), GzipCompress(b));
  o.seed = 2;
  EXPECT_NE(FormatCarmenLog(Simulate(w, o), DescribeSimulation("corridor", o)), a);
}

TEST(Simulation, WorldWithoutWaypointsIsAnError) {
  World w = BuiltinWorld("hall");
  w.waypoints.clear();
  EXPECT_THROW(Simulate(w, SimulationOptions{}), Error);
}

}  // namespace
}  // namespace slam2d::sim
