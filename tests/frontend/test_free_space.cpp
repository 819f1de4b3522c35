// SPDX-License-Identifier: MIT
// Free-space classification of scan points against earlier views (MovedPoints), checked
// against scans ray-cast in known worlds where it is known which points lie on something that
// moved.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "room_world.h"
#include "slam2d/frontend/free_space.h"

namespace slam2d {
namespace {

using testing::CastRay;
using testing::RayCastScan;
using testing::ScanSpec;
using testing::World;

/// A 180-degree front scanner with 1-degree beams, as the CARMEN logs' FLASER.
ScanSpec FrontScanner() {
  ScanSpec s;
  s.beams = 181;
  s.angle_min = -std::numbers::pi / 2.0;
  s.angle_increment = std::numbers::pi / 180.0;
  s.max_range = 30.0;
  return s;
}

/// Adds a closed polygon approximating a disc (a person) of radius r at c.
void AddDisc(World& w, const Eigen::Vector2d& c, double r) {
  constexpr int kSides = 24;
  for (int i = 0; i < kSides; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / kSides,
                 a1 = 2.0 * std::numbers::pi * (i + 1) / kSides;
    w.push_back({c + r * Eigen::Vector2d(std::cos(a0), std::sin(a0)),
                 c + r * Eigen::Vector2d(std::cos(a1), std::sin(a1))});
  }
}

PointCloud2 Points(const LaserScan& scan) {
  PointCloud2 p;
  for (const Eigen::Vector2d& q : ScanToPoints(scan)) p.push_back(q);
  return p;
}

TEST(Classify, OpenSpaceIsSeenThroughAndWhatLiesBehindAWallIsNot) {
  World wall = {{{5.0, -20.0}, {5.0, 20.0}}};  // 5 m ahead, facing the sensor
  const RangeView view = MakeRangeView(RayCastScan(wall, Pose2(), FrontScanner()), 1e9);
  EXPECT_EQ(Classify(view, {2.0, 0.3}, 0.3), Seen::kThrough);   // in front of the wall
  EXPECT_EQ(Classify(view, {5.0, 0.3}, 0.3), Seen::kHit);       // on it
  EXPECT_EQ(Classify(view, {4.8, -1.0}, 0.3), Seen::kHit);      // within the margin of it
  EXPECT_EQ(Classify(view, {7.0, 0.3}, 0.3), Seen::kUnknown);   // behind it
  EXPECT_EQ(Classify(view, {-2.0, 0.3}, 0.3), Seen::kUnknown);  // behind the scanner (180 deg)
  // A sensor mounted 0.2 m ahead of the robot and turned by 0.3 rad (the robot at the
  // origin): the point is placed in the sensor's frame (were the offset ignored, the first
  // would read as seen through).
  LaserScan turned = RayCastScan(wall, Pose2(0.2, 0.0, 0.3), FrontScanner());
  turned.sensor_offset = Pose2(0.2, 0.0, 0.3);
  const RangeView mounted = MakeRangeView(turned, 1e9);
  EXPECT_EQ(Classify(mounted, {5.0, 2.0}, 0.05), Seen::kHit);
  EXPECT_EQ(Classify(mounted, {4.7, 2.0}, 0.05), Seen::kThrough);
}

TEST(Classify, BeamsMayStartAnywhereAndRunEitherWay) {
  // A 360-degree scanner whose beams start at 0 and one whose beams run clockwise from +90
  // degrees: points on every side of them, in front of a surrounding box, are seen through,
  // and the box itself is hit.
  World box;
  testing::AddBox(box, -5.0, -5.0, 5.0, 5.0);
  ScanSpec full;
  full.beams = 360;
  full.angle_min = 0.0;
  full.angle_increment = 2.0 * std::numbers::pi / 360.0;
  ScanSpec clockwise = FrontScanner();
  clockwise.angle_min = std::numbers::pi / 2.0;
  clockwise.angle_increment = -std::numbers::pi / 180.0;
  const RangeView all_round = MakeRangeView(RayCastScan(box, Pose2(), full), 1e9);
  const RangeView reversed = MakeRangeView(RayCastScan(box, Pose2(), clockwise), 1e9);
  for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0.1), Eigen::Vector2d(0.1, 1),
                                   Eigen::Vector2d(-1, 0.1), Eigen::Vector2d(-0.1, -1)}) {
    EXPECT_EQ(Classify(all_round, 2.0 * d.normalized(), 0.3), Seen::kThrough) << d.transpose();
    EXPECT_EQ(Classify(all_round, 5.0 / d.cwiseAbs().maxCoeff() * d, 0.3), Seen::kHit)
        << d.transpose();
    const Seen front = d.x() > 0.0 ? Seen::kThrough : Seen::kUnknown;  // it looks ahead only
    EXPECT_EQ(Classify(reversed, 2.0 * d.normalized(), 0.3), front) << d.transpose();
  }
}

/// ClassifyInSensorFrame as first written: the beam index from std::atan2.
Seen ClassifyWithStdAtan2(const RangeView& view, const Eigen::Vector2d& p, double margin) {
  if (view.ranges.size() < 2 || !(view.angle_increment != 0.0)) return Seen::kUnknown;
  const double range = p.norm();
  constexpr double kTwoPi = 6.283185307179586;
  double from_first = std::atan2(p.y(), p.x()) - view.angle_min;
  if (view.angle_increment < 0.0) from_first = -from_first;
  from_first -= kTwoPi * std::floor(from_first / kTwoPi);
  const double f = from_first / std::abs(view.angle_increment);
  if (!(f >= 0.0) || f > static_cast<double>(view.ranges.size() - 1)) return Seen::kUnknown;
  const std::size_t i0 = static_cast<std::size_t>(f);
  const std::size_t i1 = std::min(i0 + 1, view.ranges.size() - 1);
  const double r0 = view.ranges[i0], r1 = view.ranges[i1];
  if (std::isnan(r0) || std::isnan(r1)) return Seen::kUnknown;
  if (std::min(r0, r1) > range + margin) return Seen::kThrough;
  if (std::abs(r0 - range) <= margin || std::abs(r1 - range) <= margin) return Seen::kHit;
  return Seen::kUnknown;
}

TEST(Classify, EqualsTheStdAtan2BeamIndexOnAndBetweenEveryBeam) {
  // Ranges that differ from beam to beam (so a beam index off by one changes the answer), for
  // scanners that start anywhere and run either way; points exactly on each beam's bearing,
  // a hair either side of it, half-way between beams, at the sensor, and random ones.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> range(0.5, 9.0), angle(-4.0, 4.0);
  struct Spec {
    int beams;
    double angle_min, increment;
  };
  const Spec specs[] = {{181, -std::numbers::pi / 2.0, std::numbers::pi / 180.0},
                        {360, 0.0, 2.0 * std::numbers::pi / 360.0},
                        {1081, -2.35619449, 0.004363323},
                        {181, std::numbers::pi / 2.0, -std::numbers::pi / 180.0},
                        {720, 3.0, -2.0 * std::numbers::pi / 720.0},
                        {181, 40.0, 0.01},  // beyond the turns the fast path takes off
                        {500, 0.0, 1e-12}};
  std::size_t compared = 0;
  for (const Spec& spec : specs) {
    RangeView view;
    view.angle_min = spec.angle_min;
    view.angle_increment = spec.increment;
    for (int i = 0; i < spec.beams; ++i) {
      view.ranges.push_back(i % 7 == 3 ? std::numeric_limits<float>::quiet_NaN()
                                       : static_cast<float>(1.0 + (i * 37 % 11)));
    }
    std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
    for (int i = 0; i < spec.beams; ++i) {
      for (const double offset : {0.0, 1e-15, -1e-15, 1e-12, -1e-12, 1e-9, -1e-9, 0.5}) {
        const double a = spec.angle_min + (i + offset) * spec.increment;
        const double r = 1.0 + (i * 37 % 11) + (i % 3 - 1) * 0.2;
        points.push_back(r * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
    }
    for (int i = 0; i < 20000; ++i) {
      const double a = angle(rng);
      points.push_back(range(rng) * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    for (const Eigen::Vector2d& p : points) {
      ASSERT_EQ(ClassifyInSensorFrame(view, p, 0.3), ClassifyWithStdAtan2(view, p, 0.3))
          << "beams " << spec.beams << " from " << spec.angle_min << " point " << p.transpose();
      ++compared;
    }
  }
  EXPECT_GT(compared, 100000u);
}

TEST(Classify, NoReturnSaysNothing) {
  World nothing;  // every beam reads "no return"
  const RangeView view = MakeRangeView(RayCastScan(nothing, Pose2(), FrontScanner()), 1e9);
  for (float r : view.ranges) EXPECT_TRUE(std::isnan(r));
  EXPECT_EQ(Classify(view, {2.0, 0.3}, 0.3), Seen::kUnknown);
  // Readings beyond the view's max_range count as no return too.
  World wall = {{{5.0, -20.0}, {5.0, 20.0}}};
  const RangeView near = MakeRangeView(RayCastScan(wall, Pose2(), FrontScanner()), 4.0);
  EXPECT_EQ(Classify(near, {2.0, 0.3}, 0.3), Seen::kUnknown);
}

// The property the filter rests on: a point on a static surface is never seen through from
// another pose, whatever the surface's angle to the beams (grazing included), where both of
// the view's beams beside it reach that surface. Where one passes beside the surface's end
// (seen from the view), the other may hit the surface beyond the point: those edge points are
// counted and bounded, not excluded by the classification.
TEST(Classify, StaticSurfacesAreNeverSeenThroughFromElsewhere) {
  const World room = testing::RoomWorld();
  const ScanSpec spec = FrontScanner();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.5, 9.5), y(0.5, 7.5),
      th(-std::numbers::pi, std::numbers::pi);
  auto free_pose = [&] {
    for (;;) {
      const Pose2 p(x(rng), y(rng), th(rng));
      bool clear = true;
      for (int k = 0; k < 16; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 16;
        clear = clear && CastRay(room, p.translation(), {std::cos(a), std::sin(a)}) > 0.3;
      }
      if (clear) return p;
    }
  };
  // Whether both beams of the view beside world point q reach the segment q lies on.
  auto both_beams_reach_its_surface = [&](const Pose2& T_view, const Eigen::Vector2d& q) {
    const Eigen::Vector2d v = T_view.inverse() * q;
    const double f = (std::atan2(v.y(), v.x()) - spec.angle_min) / spec.angle_increment;
    for (const auto& s : room) {
      const Eigen::Vector2d e = s.b - s.a;
      const double u = std::clamp((q - s.a).dot(e) / e.squaredNorm(), 0.0, 1.0);
      if ((s.a + u * e - q).norm() > 1e-6) continue;
      for (const double i : {std::floor(f), std::floor(f) + 1.0}) {
        const double a = T_view.theta() + spec.angle_min + i * spec.angle_increment;
        if (!std::isfinite(CastRay({s}, T_view.translation(), {std::cos(a), std::sin(a)})))
          return false;
      }
      return true;
    }
    return false;
  };
  int tested = 0, through = 0, through_at_edges = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Pose2 T_view = free_pose(), T_now = free_pose();
    const RangeView view = MakeRangeView(RayCastScan(room, T_view, spec), 1e9);
    const Pose2 T_view_now = T_view.inverse() * T_now;
    for (const Eigen::Vector2d& p : Points(RayCastScan(room, T_now, spec))) {
      if (Classify(view, T_view_now * p, 0.05) == Seen::kThrough) {
        (both_beams_reach_its_surface(T_view, T_now * p) ? through : through_at_edges) += 1;
      }
      ++tested;
    }
  }
  std::printf("%d points: %d seen through, %d more at edges\n", tested, through, through_at_edges);
  EXPECT_GT(tested, 40000);
  EXPECT_EQ(through, 0);
  EXPECT_LT(through_at_edges, tested / 1000);
}

// A person walking beside the robot along a corridor: the views are the robot's earlier
// poses, where the person was elsewhere. Every point on the person is flagged and no point
// of the walls is.
TEST(MovedPoints, APersonWalkingWithTheRobotIsFlaggedAndTheWallsAreNot) {
  const World corridor = {{{-50.0, -1.5}, {50.0, -1.5}},
                          {{-50.0, 1.5}, {50.0, 1.5}},
                          {{4.0, 1.5}, {4.0, 1.2}}};  // and a door jamb
  const Eigen::Vector2d beside(1.2, 1.0);             // robot frame
  std::vector<RangeView> views;
  std::vector<Pose2> poses;
  for (int k = 0; k < 12; ++k) {
    const Pose2 T(-3.0 + 0.25 * k, 0.0, 0.0);
    World w = corridor;
    AddDisc(w, T * beside, 0.2);
    views.push_back(MakeRangeView(RayCastScan(w, T, FrontScanner()), 1e9));
    poses.push_back(T);
  }
  std::vector<PlacedView> placed;
  for (std::size_t k = 0; k < views.size(); ++k) placed.push_back({poses[k], &views[k]});

  const Pose2 T_now(0.1, 0.0, 0.0);
  World now = corridor;
  AddDisc(now, T_now * beside, 0.2);
  const PointCloud2 points = Points(RayCastScan(now, T_now, FrontScanner()));
  const std::vector<std::uint8_t> moved = MovedPoints(points, T_now, placed, {});
  ASSERT_EQ(moved.size(), points.size());
  int on_person = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool person = (points[i] - beside).norm() < 0.21;
    on_person += person;
    EXPECT_EQ(moved[i] != 0, person) << "point " << points[i].transpose();
  }
  EXPECT_GE(on_person, 10);
}

// A pole thinner than the beams' spacing is straddled by some views' beams and hit by
// others': it is kept while the views that hit it are at least as many.
TEST(MovedPoints, AThinPoleHitByAsManyViewsAsSeeThroughItIsKept) {
  World room = {{{8.0, -20.0}, {8.0, 20.0}}};
  const Eigen::Vector2d pole(5.0, 0.02);
  AddDisc(room, pole, 0.02);
  std::vector<RangeView> views;
  std::vector<PlacedView> placed;
  std::vector<Pose2> poses;
  int hits = 0, throughs = 0;
  for (int k = 0; k < 12; ++k) poses.emplace_back(-0.3 * k, 0.013 * k, 0.0);
  for (const Pose2& T : poses)
    views.push_back(MakeRangeView(RayCastScan(room, T, FrontScanner()), 1e9));
  for (std::size_t k = 0; k < views.size(); ++k) {
    placed.push_back({poses[k], &views[k]});
    const Seen s =
        Classify(views[k], poses[k].inverse() * (pole - Eigen::Vector2d(0.02, 0.0)), 0.3);
    hits += s == Seen::kHit;
    throughs += s == Seen::kThrough;
  }
  std::printf("pole: %d views hit it, %d see through it\n", hits, throughs);
  ASSERT_GT(throughs, 0);  // the test is about a pole some views miss
  ASSERT_GT(hits, 0);
  const PointCloud2 front = {pole - Eigen::Vector2d(0.02, 0.0)};  // the pole as seen now
  const auto moved = MovedPoints(front, Pose2(), placed, {});
  EXPECT_EQ(moved[0] != 0, throughs > hits) << hits << " hits, " << throughs << " through";
  // And with the views that hit it dropped, it counts as moved.
  std::vector<PlacedView> missing;
  for (std::size_t k = 0; k < views.size(); ++k) {
    if (Classify(views[k], poses[k].inverse() * front[0], 0.3) == Seen::kThrough)
      missing.push_back(placed[k]);
  }
  EXPECT_EQ(MovedPoints(front, Pose2(), missing, {})[0], missing.size() >= 2 ? 1 : 0);
}

TEST(MovedPoints, NeedsMinThroughViews) {
  World wall = {{{5.0, -20.0}, {5.0, 20.0}}};
  const RangeView view = MakeRangeView(RayCastScan(wall, Pose2(), FrontScanner()), 1e9);
  const PointCloud2 points = {{2.0, 0.3}};
  const std::vector<PlacedView> one = {{Pose2(), &view}},
                                two = {{Pose2(), &view}, {Pose2(), &view}};
  DynamicPointOptions o;
  o.min_through = 2;
  EXPECT_EQ(MovedPoints(points, Pose2(), one, o)[0], 0);
  EXPECT_EQ(MovedPoints(points, Pose2(), two, o)[0], 1);
  o.min_through = 1;
  EXPECT_EQ(MovedPoints(points, Pose2(), one, o)[0], 1);
  EXPECT_TRUE(MovedPoints({}, Pose2(), two, o).empty());
}

}  // namespace
}  // namespace slam2d
