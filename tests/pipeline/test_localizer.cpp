// SPDX-License-Identifier: MIT
// Localisation in a fixed map of the simulated office: a map from one seed's tour, logs of
// another seed started elsewhere on the tour, scored against the simulator's exact truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "slam2d/core/error.h"
#include "slam2d/pipeline/localizer.h"
#include "slam2d/sim/builtin_worlds.h"
#include "slam2d/sim/simulator.h"

namespace slam2d {
namespace {

/// A session of the office mapped along seed 1's tour: a keyframe every 0.3 m or 0.3 rad at
/// its true pose. The map frame is the first run's start (as slam2d run's: its first
/// keyframe), so T_map_world = start^-1.
struct OfficeMap {
  sim::World world = sim::BuiltinWorld("office");
  Pose2 T_map_world = world.start.inverse();
  Session session;

  OfficeMap() {
    sim::SimulationOptions o;
    o.seed = 1;
    const sim::SimulationResult run = sim::Simulate(world, o);
    Pose2 last;
    for (std::size_t i = 0; i < run.scans.size(); ++i) {
      const Pose2 T_map_robot = T_map_world * run.ground_truth[i].pose;
      const Pose2 d = last.between(T_map_robot);
      if (i > 0 && d.translation().norm() < 0.3 && std::abs(d.theta()) < 0.3) continue;
      SessionKeyframe k;
      k.id = NodeId(static_cast<std::int64_t>(session.keyframes.size()));
      k.scan_index = i;
      k.timestamp = run.scans[i].timestamp;
      k.pose = T_map_robot;
      k.points = Preprocess(run.scans[i], PipelineConfig{}.preprocess);  // as slam2d run's
      session.keyframes.push_back(std::move(k));
      last = T_map_robot;
    }
    session.laser = GeometryOf(run.scans.front());
  }
};

const OfficeMap& Map() {
  static const OfficeMap map;
  return map;
}

/// Seed 7's tour from waypoint `start_index`, its first `scans` scans.
sim::SimulationResult SecondLog(std::size_t start_index, std::size_t scans) {
  sim::SimulationOptions o;
  o.seed = 7;
  o.start_time = 2e8;
  o.max_scans = scans;
  return sim::Simulate(sim::TourFrom(Map().world, start_index), o);
}

struct Errors {
  double position = 0.0, heading = 0.0;
};
Errors ErrorOf(const Pose2& T_map_robot, const Pose2& T_world_truth) {
  const Pose2 e = (Map().T_map_world * T_world_truth).between(T_map_robot);
  return {e.translation().norm(), std::abs(e.theta())};
}

TEST(Localizer, TracksAnotherSeedFromAnotherStartWithinThreeCentimetres) {
  const sim::SimulationResult log = SecondLog(18, 1500);
  Localizer localizer(Map().session);
  for (const LaserScan& s : log.scans) localizer.AddScan(s);
  const std::vector<LocalizedScan>& out = localizer.scans();
  ASSERT_EQ(out.size(), log.scans.size());
  std::size_t localized = 0;
  double sq = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].state != LocalizationState::kLocalized) continue;
    ++localized;
    const Errors e = ErrorOf(out[i].T_map_robot, log.ground_truth[i].pose);
    sq += e.position * e.position;
    EXPECT_LT(e.heading, 0.02) << i;
  }
  const double fraction = static_cast<double>(localized) / static_cast<double>(out.size());
  const double ate = std::sqrt(sq / static_cast<double>(localized));
  RecordProperty("localised_fraction", std::to_string(fraction));
  RecordProperty("ate_m", std::to_string(ate));
  EXPECT_GE(fraction, 0.99);
  EXPECT_LE(ate, 0.03);
  ASSERT_FALSE(localizer.events().empty());
  EXPECT_EQ(localizer.events().front().kind, LocalizationEvent::Kind::kInitialized);
}

TEST(Localizer, GlobalInitialisationFromRandomStartsIsRight) {
  // 20 random starting scans of the whole tour: from each, a fresh localiser without an
  // initial pose is given the scans until its global search is confirmed.
  const sim::SimulationResult log = SecondLog(18, 0);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, log.scans.size() - 301);
  int correct = 0;
  const int starts = 20;
  Localizer localizer(Map().session);
  for (int t = 0; t < starts; ++t) {
    const std::size_t first = pick(rng);
    localizer.Restart();
    std::size_t i = first;
    while (localizer.events().empty() && i < first + 300) localizer.AddScan(log.scans[i++]);
    if (localizer.events().empty()) {
      std::printf("start %zu: not initialised within 300 scans\n", first);
      continue;
    }
    const LocalizationEvent& e = localizer.events().front();
    std::size_t at = first;
    while (log.scans[at].timestamp != e.timestamp) ++at;
    const Errors err = ErrorOf(e.T_map_robot, log.ground_truth[at].pose);
    const bool right = err.position <= 0.2 && err.heading <= 0.1;
    correct += right;
    if (!right)
      std::printf("start %zu: placed %.2f m, %.3f rad off\n", first, err.position, err.heading);
  }
  RecordProperty("global_init_correct", correct);
  EXPECT_GE(correct, 19);  // >= 95 %
}

TEST(Localizer, AKidnappedRobotIsFoundAgain) {
  // Scans 0-299 of the tour from waypoint 18, then the same log's scans 2500-2899: the robot
  // is carried elsewhere between two scans, and its odometry jumps with it.
  const sim::SimulationResult log = SecondLog(18, 2900);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < 300; ++i) order.push_back(i);
  for (std::size_t i = 2500; i < 2900; ++i) order.push_back(i);
  Localizer localizer(Map().session);
  for (std::size_t i : order) localizer.AddScan(log.scans[i]);
  std::vector<LocalizationEvent::Kind> kinds;
  for (const LocalizationEvent& e : localizer.events()) kinds.push_back(e.kind);
  using K = LocalizationEvent::Kind;
  ASSERT_EQ(kinds, (std::vector<K>{K::kInitialized, K::kLost, K::kRelocalized}));
  EXPECT_NEAR(localizer.events()[1].timestamp, log.scans[2500].timestamp, 0.5);
  std::size_t after = 0, right = 0;
  for (std::size_t k = 300; k < order.size(); ++k) {
    const LocalizedScan& s = localizer.scans()[k];
    if (s.state != LocalizationState::kLocalized) continue;
    ++after;
    const Errors e = ErrorOf(s.T_map_robot, log.ground_truth[order[k]].pose);
    right += e.position < 0.1 && e.heading < 0.05;
  }
  EXPECT_GE(after, 350u);  // found again within 50 scans
  EXPECT_EQ(right, after);
}

TEST(Localizer, ALogOutsideTheMapIsNeverLocalised) {
  // The corridor world's log against the office map: nothing there fits.
  sim::SimulationOptions o;
  o.seed = 2;
  o.max_scans = 60;
  const sim::SimulationResult log = sim::Simulate(sim::BuiltinWorld("corridor"), o);
  Localizer localizer(Map().session);
  for (const LaserScan& s : log.scans) localizer.AddScan(s);
  for (const LocalizedScan& s : localizer.scans()) {
    EXPECT_EQ(s.state, LocalizationState::kNotLocalized) << s.timestamp;
  }
  EXPECT_TRUE(localizer.events().empty());
  EXPECT_THROW(Localizer(Session{}), Error);
}

}  // namespace
}  // namespace slam2d
