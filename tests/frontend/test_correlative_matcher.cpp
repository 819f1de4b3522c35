// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "room_world.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Scene {
  PointCloud2 target, source;
  Pose2 truth;
};

Scene RoomScene(double noise_std, unsigned seed) {
  const auto world = testing::RoomWorld();
  testing::ScanSpec spec;
  spec.noise_std = noise_std;
  std::mt19937 rng(seed);
  const Pose2 a(3.5, 3.0, 0.3), b(4.6, 3.6, 0.9);
  return {Preprocess(testing::RayCastScan(world, a, spec, &rng)),
          Preprocess(testing::RayCastScan(world, b, spec, &rng)), a.between(b)};
}

TEST(LikelihoodGrid, ValuesFollowTheGaussianAndLevelsBoundFinerOnes) {
  const PointCloud2 target = {{0.0, 0.0}, {1.0, 0.5}};
  LikelihoodGridOptions o;
  o.levels = 4;
  const LikelihoodGrid g = BuildLikelihoodGrid(target, o);
  ASSERT_EQ(g.levels.size(), 4u);
  for (int y = 0; y < g.height; y += 3) {
    for (int x = 0; x < g.width; x += 3) {
      const Eigen::Vector2d c =
          g.origin + (Eigen::Vector2d(x, y) + Eigen::Vector2d::Constant(0.5)) * g.resolution;
      const double d = std::min((c - target[0]).norm(), (c - target[1]).norm());
      const double expected =
          d > 3.0 * o.sigma ? 0.0 : 255.0 * std::exp(-d * d / (2 * o.sigma * o.sigma));
      EXPECT_NEAR(g.At(0, x, y), expected, 0.51) << x << "," << y;
      for (int h = 1; h < 4; ++h) {
        int m = 0;
        for (int dy = 0; dy < (1 << h); ++dy)
          for (int dx = 0; dx < (1 << h); ++dx) m = std::max<int>(m, g.At(0, x + dx, y + dy));
        EXPECT_EQ(g.At(h, x, y), m);
      }
    }
  }
  EXPECT_TRUE(BuildLikelihoodGrid({}).empty());
  EXPECT_THROW(BuildLikelihoodGrid({{std::nan(""), 0.0}}), Error);
  EXPECT_THROW(BuildLikelihoodGrid({{0, 0}, {1000, 0}}), Error);
}

// Brute-force reference of the grid's definition: every cell against every point, every
// coarse cell as the maximum over its 2^h x 2^h fine cells (cells beyond the grid are 0).
std::vector<std::vector<int>> ReferenceLevels(const PointCloud2& target, const LikelihoodGrid& g,
                                              const LikelihoodGridOptions& o) {
  const double cutoff = o.cutoff_sigmas * o.sigma;
  std::vector<std::vector<int>> levels(
      static_cast<std::size_t>(o.levels),
      std::vector<int>(static_cast<std::size_t>(g.width * g.height)));
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      int v = 0;
      for (const Eigen::Vector2d& p : target) {
        const double dx = g.origin.x() + (x + 0.5) * g.resolution - p.x();
        const double dy = g.origin.y() + (y + 0.5) * g.resolution - p.y();
        const double d_sq = dx * dx + dy * dy;
        if (d_sq > cutoff * cutoff) continue;
        v = std::max<int>(v, static_cast<int>(std::lround(
                                 255.0 * std::exp(-d_sq * (1.0 / (2.0 * o.sigma * o.sigma))))));
      }
      levels[0][static_cast<std::size_t>(y * g.width + x)] = v;
    }
  }
  for (int h = 1; h < o.levels; ++h) {
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        int m = 0;
        for (int yy = y; yy < std::min(g.height, y + (1 << h)); ++yy)
          for (int xx = x; xx < std::min(g.width, x + (1 << h)); ++xx)
            m = std::max(m, levels[0][static_cast<std::size_t>(yy * g.width + xx)]);
        levels[static_cast<std::size_t>(h)][static_cast<std::size_t>(y * g.width + x)] = m;
      }
    }
  }
  return levels;
}

TEST(LikelihoodGrid, EqualsBruteForceReferenceCellForCell) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  struct Case {
    int points;
    double resolution, sigma, cutoff_sigmas;
    int levels;
  };
  for (const Case& c :
       {Case{1, 0.05, 0.1, 3.0, 6}, Case{40, 0.05, 0.1, 3.0, 6}, Case{200, 0.05, 0.1, 3.0, 3},
        Case{60, 0.03, 0.07, 2.5, 7}, Case{30, 0.1, 0.1, 3.0, 1}, Case{25, 0.05, 0.2, 4.0, 5}}) {
    PointCloud2 target;
    for (int i = 0; i < c.points; ++i) {
      // Half the points on cell corners of the resolution, where rounding is most fragile.
      Eigen::Vector2d p(u(rng), u(rng));
      if (i % 2 == 1) p = (p / c.resolution).array().round().matrix() * c.resolution;
      target.push_back(p);
    }
    LikelihoodGridOptions o;
    o.resolution = c.resolution;
    o.sigma = c.sigma;
    o.cutoff_sigmas = c.cutoff_sigmas;
    o.levels = c.levels;
    const LikelihoodGrid g = BuildLikelihoodGrid(target, o);
    ASSERT_EQ(g.levels.size(), static_cast<std::size_t>(c.levels));
    const auto expected = ReferenceLevels(target, g, o);
    for (int h = 0; h < c.levels; ++h) {
      int mismatches = 0, nonzero = 0;
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          const int want =
              expected[static_cast<std::size_t>(h)][static_cast<std::size_t>(y * g.width + x)];
          mismatches += g.At(h, x, y) != want;
          nonzero += want != 0;
        }
      }
      EXPECT_EQ(mismatches, 0) << c.points << " points, level " << h;
      EXPECT_GT(nonzero, 0);
    }
  }
}

// The source's grid cells at every heading of the search (the matcher's angular step rule).
struct Discretised {
  std::vector<std::vector<Eigen::Vector2i>> scans;
  std::vector<double> headings;
};
Discretised Discretise(const PointCloud2& source, const LikelihoodGrid& grid, const Pose2& guess,
                       const CorrelativeOptions& o) {
  double max_range = 0.0;
  for (const auto& p : source) max_range = std::max(max_range, p.norm());
  const double res = grid.resolution;
  const double step = std::acos(1.0 - res * res / (2.0 * max_range * max_range));
  const int n = static_cast<int>(std::ceil(o.angular_window / step));
  Discretised d;
  for (int k = -n; k <= n; ++k) {
    const Pose2 T(guess.translation(), guess.theta() + k * step);
    std::vector<Eigen::Vector2i> cells;
    for (const auto& p : source) {
      const Eigen::Vector2d q = (T * p - grid.origin) / res;
      cells.emplace_back(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
    }
    d.scans.push_back(cells);
    d.headings.push_back(guess.theta() + k * step);
  }
  return d;
}

// Reference of the search's definition: the source discretised per heading, scores read
// with bounds checks, the same depth-first branch and bound (children best first, ties in
// generation order).
// `top_ties`, if given: how many top-level candidates share the best bound.
CorrelativeResult ReferenceMatch(const PointCloud2& source, const LikelihoodGrid& grid,
                                 const Pose2& guess, const CorrelativeOptions& o,
                                 int* top_ties = nullptr) {
  struct Cand {
    int a, x, y;
    double score;
  };
  const double res = grid.resolution;
  // Not a structured binding: clang 14 cannot capture one in the lambdas below.
  const Discretised discretised = Discretise(source, grid, guess, o);
  const auto& scans = discretised.scans;
  const auto& headings = discretised.headings;
  const int window = static_cast<int>(std::ceil(o.linear_window / res));
  std::size_t evaluated = 0;
  const auto score = [&](int h, const Cand& c) {
    ++evaluated;
    long sum = 0;
    for (const auto& cell : scans[static_cast<std::size_t>(c.a)])
      sum += grid.At(h, cell.x() + c.x, cell.y() + c.y);
    return static_cast<double>(sum) / (255.0 * static_cast<double>(source.size()));
  };
  const auto by_score = [](const Cand& a, const Cand& b) { return a.score > b.score; };
  std::function<Cand(const std::vector<Cand>&, int, Cand)> branch =
      [&](const std::vector<Cand>& cands, int h, Cand best) {
        for (const Cand& c : cands) {
          if (c.score <= best.score) break;
          if (h == 0) return c;
          const int half = 1 << (h - 1);
          std::vector<Cand> children;
          for (int dy : {0, half}) {
            for (int dx : {0, half}) {
              Cand child{c.a, c.x + dx, c.y + dy, 0.0};
              if (child.x > window || child.y > window) continue;
              child.score = score(h - 1, child);
              children.push_back(child);
            }
          }
          std::stable_sort(children.begin(), children.end(), by_score);
          best = branch(children, h - 1, best);
        }
        return best;
      };
  const int top = static_cast<int>(grid.levels.size()) - 1;
  std::vector<Cand> cands;
  for (int a = 0; a < static_cast<int>(scans.size()); ++a)
    for (int y = -window; y <= window; y += 1 << top)
      for (int x = -window; x <= window; x += 1 << top) {
        Cand c{a, x, y, 0.0};
        c.score = score(top, c);
        cands.push_back(c);
      }
  // Top-level ties are broken as the matcher does (std::sort of the same sequence).
  std::sort(cands.begin(), cands.end(), by_score);
  if (top_ties != nullptr) {
    *top_ties = static_cast<int>(std::count_if(
        cands.begin(), cands.end(), [&](const Cand& c) { return c.score == cands[0].score; }));
  }
  const Cand best = branch(cands, top, Cand{-1, 0, 0, o.min_score});
  CorrelativeResult r;
  r.evaluated = evaluated;
  if (best.a < 0) return r;
  r.found = true;
  r.score = best.score;
  r.T_target_source = Pose2(guess.x() + best.x * res, guess.y() + best.y * res,
                            headings[static_cast<std::size_t>(best.a)]);
  return r;
}

TEST(CorrelativeMatcher, EqualsReferenceSearchExactly) {
  const Scene s = RoomScene(0.01, 4);
  const LikelihoodGrid grid = BuildLikelihoodGrid(s.target);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int found = 0;
  // Windows from small to wider than the matcher's margins (30 m: some points then read with
  // bounds checks); guesses near the truth, off it and far outside the target.
  for (const double window : {0.3, 1.0, 3.0, 30.0}) {
    for (int i = 0; i < (window > 10.0 ? 2 : 8); ++i) {
      const double far = i == 7 ? 15.0 : 1.0;
      const Pose2 guess =
          s.truth * Pose2(far * window * u(rng), far * window * u(rng), 0.3 * u(rng));
      CorrelativeOptions o;
      o.linear_window = window;
      o.angular_window = window > 10.0 ? 2 * kDeg : 10 * kDeg;
      o.min_score = 0.05;
      const CorrelativeResult got = MatchCorrelative(s.source, grid, guess, o);
      const CorrelativeResult want = ReferenceMatch(s.source, grid, guess, o);
      ASSERT_EQ(got.found, want.found) << window << " " << guess;
      EXPECT_EQ(got.evaluated, want.evaluated) << window << " " << guess;
      if (!want.found) continue;
      ++found;
      EXPECT_EQ(got.score, want.score);
      EXPECT_EQ(got.T_target_source.x(), want.T_target_source.x());
      EXPECT_EQ(got.T_target_source.y(), want.T_target_source.y());
      EXPECT_EQ(got.T_target_source.theta(), want.T_target_source.theta());
    }
  }
  EXPECT_GT(found, 10);
}

// A corridor's two walls, the source a stretch of them: placements along the corridor score
// the same, so the top level holds exact ties, and children the matcher stops scoring once they
// cannot beat the best (the reference scores every one) must leave the same winner.
TEST(CorrelativeMatcher, EqualsReferenceSearchAmongTies) {
  PointCloud2 target, source;
  for (int i = -200; i <= 200; ++i) {
    for (const double y : {-1.0, 1.0}) {
      target.emplace_back(0.05 * i, y);
      if (std::abs(i) <= 40) source.emplace_back(0.05 * i, y);
    }
  }
  const LikelihoodGrid grid = BuildLikelihoodGrid(target);
  for (const double window : {1.0, 3.0}) {
    for (const double dx : {-0.4, 0.0, 0.55}) {
      const Pose2 guess(dx, 0.1, 0.0);
      CorrelativeOptions o;
      o.linear_window = window;
      o.angular_window = 2 * kDeg;
      o.min_score = 0.05;
      const CorrelativeResult got = MatchCorrelative(source, grid, guess, o);
      int ties = 0;
      const CorrelativeResult want = ReferenceMatch(source, grid, guess, o, &ties);
      EXPECT_GT(ties, 1) << window << " " << dx;
      ASSERT_TRUE(got.found && want.found) << window << " " << dx;
      EXPECT_EQ(got.evaluated, want.evaluated) << window << " " << dx;
      EXPECT_EQ(got.score, want.score);
      EXPECT_EQ(got.T_target_source.x(), want.T_target_source.x()) << window << " " << dx;
      EXPECT_EQ(got.T_target_source.y(), want.T_target_source.y());
      EXPECT_EQ(got.T_target_source.theta(), want.T_target_source.theta());
      // The corridor fixes y (the walls) and the heading, and x only to the lattice: the
      // placement lies on the walls.
      EXPECT_NEAR(got.T_target_source.y(), 0.0, 0.051);  // a cell: the walls lie on cell edges
    }
  }
}

TEST(CorrelativeMatcher, BranchAndBoundEqualsExhaustiveSearch) {
  const Scene s = RoomScene(0.0, 1);
  const Pose2 guess = s.truth * Pose2(0.3, -0.2, 5 * kDeg);
  CorrelativeOptions o;
  o.linear_window = 0.5;
  o.angular_window = 8 * kDeg;
  LikelihoodGridOptions flat;
  flat.levels = 1;  // a single level: every lattice pose is scored exactly
  const CorrelativeResult exhaustive =
      MatchCorrelative(s.source, BuildLikelihoodGrid(s.target, flat), guess, o);
  const CorrelativeResult bnb = MatchCorrelative(s.source, BuildLikelihoodGrid(s.target), guess, o);
  ASSERT_TRUE(exhaustive.found && bnb.found);
  EXPECT_DOUBLE_EQ(bnb.score, exhaustive.score);
  EXPECT_LT(bnb.evaluated * 5, exhaustive.evaluated);
}

TEST(CorrelativeMatcher, RecoversLargeInitialErrors) {
  for (const double noise : {0.0, 0.02}) {
    const Scene s = RoomScene(noise, 2);
    for (const Pose2& d :
         {Pose2(1.5, -1.0, 25 * kDeg), Pose2(-1.2, 1.4, -20 * kDeg), Pose2(0.8, 0.8, 28 * kDeg)}) {
      const Pose2 guess = s.truth * d;
      const CorrelativeResult r = MatchCorrelative(s.source, BuildLikelihoodGrid(s.target), guess);
      ASSERT_TRUE(r.found) << r.message;
      const Pose2 e = s.truth.between(r.T_target_source);
      EXPECT_LT(e.translation().norm(), 0.05)
          << "noise " << noise << " guess " << guess << " got " << r.T_target_source;
      EXPECT_LT(std::abs(e.theta()), 1.0 * kDeg) << r.T_target_source;
      EXPECT_GT(r.hit_fraction, 0.8);
      EXPECT_GT(r.score, 0.5);
    }
  }
}

// The best score over every lattice placement (every heading and offset of the search) whose
// offset lies farther than `radius` cells from (bx, by): exhaustive, bounds-checked reads.
double ExhaustiveBestOutside(const PointCloud2& source, const LikelihoodGrid& grid,
                             const Pose2& guess, const CorrelativeOptions& o, int bx, int by,
                             double radius) {
  const int window = static_cast<int>(std::ceil(o.linear_window / grid.resolution));
  double best = 0.0;
  for (const std::vector<Eigen::Vector2i>& cells : Discretise(source, grid, guess, o).scans) {
    for (int y = -window; y <= window; ++y) {
      for (int x = -window; x <= window; ++x) {
        if ((x - bx) * (x - bx) + (y - by) * (y - by) <= radius * radius) continue;
        long sum = 0;
        for (const auto& c : cells) sum += grid.At(0, c.x() + x, c.y() + y);
        best = std::max(best, static_cast<double>(sum) / (255.0 * static_cast<double>(source.size())));
      }
    }
  }
  return best;
}

// A corridor 2 m wide whose walls have a door every 2 m, seen from a robot in it: the scan
// fits the corridor at its true place and one door period either way.
Scene DoorCorridorScene() {
  const auto wall = [](double y, double x0, double x1, PointCloud2& out) {
    for (double x = x0; x <= x1; x += 0.05) {
      const double phase = std::fmod(x + 100.0, 2.0);
      if (phase > 0.6 && phase < 1.4) continue;  // a door
      out.emplace_back(x, y);
    }
  };
  Scene s;
  wall(-1.0, -12.0, 12.0, s.target);
  wall(1.0, -12.0, 12.0, s.target);
  for (double y = -0.95; y < 1.0; y += 0.05) s.target.emplace_back(12.0, y);  // an end wall
  s.truth = Pose2(0.3, 0.1, 0.0);
  for (const auto& p : s.target) {
    const Eigen::Vector2d q = s.truth.inverse() * p;
    if (q.norm() < 4.0) s.source.push_back(q);  // what the robot sees of it
  }
  return s;
}

TEST(CorrelativeMatcher, AmbiguityTestFindsTheBestPlacementOutsideTheDisc) {
  LikelihoodGridOptions flat;
  flat.levels = 1;  // the exhaustive reference scores the fine level
  struct Case {
    Scene scene;
    Pose2 offset;
    bool ambiguous;
  };
  const Case cases[] = {{DoorCorridorScene(), Pose2(0.4, -0.1, 0.02), true},
                        {RoomScene(0.0, 5), Pose2(0.3, -0.2, 0.05), false}};
  for (const Case& c : cases) {
    CorrelativeOptions o;
    o.linear_window = 2.5;
    o.angular_window = 5 * kDeg;
    o.ambiguity_distance = 0.5;
    o.ambiguity_ratio = 0.8;
    for (const LikelihoodGridOptions& g : {flat, LikelihoodGridOptions{}}) {
      const LikelihoodGrid grid = BuildLikelihoodGrid(c.scene.target, g);
      const Pose2 guess = c.scene.truth * c.offset;
      const CorrelativeResult r = MatchCorrelative(c.scene.source, grid, guess, o);
      ASSERT_TRUE(r.found);
      EXPECT_EQ(r.ambiguous, c.ambiguous) << r.second_score << " vs best " << r.score;
      const int bx = static_cast<int>(std::lround((r.T_target_source.x() - guess.x()) / grid.resolution));
      const int by = static_cast<int>(std::lround((r.T_target_source.y() - guess.y()) / grid.resolution));
      const double outside = ExhaustiveBestOutside(c.scene.source, grid, guess, o, bx, by,
                                                   o.ambiguity_distance / grid.resolution);
      if (r.ambiguous) {
        EXPECT_DOUBLE_EQ(r.second_score, outside);
        EXPECT_GT((r.second.translation() - r.T_target_source.translation()).norm(), 0.5);
      } else {
        EXPECT_LT(outside, o.ambiguity_ratio * r.score);
      }
    }
    if (c.ambiguous) {
      // The best placement is the truth or one door period (2 m) along the corridor from it;
      // the second is another of them.
      const CorrelativeResult r =
          MatchCorrelative(c.scene.source, BuildLikelihoodGrid(c.scene.target), c.scene.truth * c.offset, o);
      for (const Pose2& p : {r.T_target_source, r.second}) {
        const Pose2 e = c.scene.truth.between(p);
        const double periods = e.x() / 2.0;
        EXPECT_LT(std::abs(periods - std::round(periods)) * 2.0, 0.1) << p;
        EXPECT_LT(std::abs(e.y()), 0.1) << p;
      }
    }
  }
}

TEST(CorrelativeMatcher, BadInputFailsWithReason) {
  const Scene s = RoomScene(0.0, 3);
  const LikelihoodGrid grid = BuildLikelihoodGrid(s.target);
  const auto expect_fail = [](const CorrelativeResult& r) {
    EXPECT_FALSE(r.found);
    EXPECT_FALSE(r.message.empty());
  };
  expect_fail(MatchCorrelative({}, grid, Pose2()));
  expect_fail(MatchCorrelative(s.source, LikelihoodGrid{}, Pose2()));
  expect_fail(MatchCorrelative(s.source, grid, Pose2(std::nan(""), 0, 0)));
  // Far outside the target: nothing scores.
  expect_fail(MatchCorrelative(s.source, grid, Pose2(100.0, 0.0, 0.0)));
}

}  // namespace
}  // namespace slam2d
