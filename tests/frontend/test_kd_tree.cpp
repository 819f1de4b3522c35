// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>

#include "slam2d/frontend/kd_tree.h"

namespace slam2d {
namespace {

PointCloud2 RandomPoints(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  PointCloud2 pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng));
  return pts;
}

std::vector<double> BruteDistances(const PointCloud2& pts, const Eigen::Vector2d& q) {
  std::vector<double> d;
  for (const auto& p : pts) d.push_back((p - q).squaredNorm());
  return d;
}

TEST(KdTree2, NearestEqualsBruteForce) {
  std::mt19937 rng(1);
  const PointCloud2 pts = RandomPoints(rng, 500);
  const KdTree2 tree(pts);
  ASSERT_EQ(tree.size(), pts.size());
  for (const auto& q : RandomPoints(rng, 300)) {
    const auto d = BruteDistances(pts, q);
    const auto best = std::min_element(d.begin(), d.end()) - d.begin();
    const auto hit = tree.Nearest(q);
    ASSERT_TRUE(hit.has_value());
    EXPECT_EQ(hit->index, static_cast<std::size_t>(best));
    EXPECT_DOUBLE_EQ(hit->distance_sq, d[static_cast<std::size_t>(best)]);
    // Gated: found only when strictly inside the gate.
    const double dist = std::sqrt(d[static_cast<std::size_t>(best)]);
    EXPECT_FALSE(tree.Nearest(q, dist * 0.999).has_value());
    EXPECT_TRUE(tree.Nearest(q, dist * 1.001).has_value());
  }
}

TEST(KdTree2, KnnAndRadiusEqualBruteForce) {
  std::mt19937 rng(2);
  const PointCloud2 pts = RandomPoints(rng, 400);
  const KdTree2 tree(pts, 4);
  for (const auto& q : RandomPoints(rng, 100)) {
    auto d = BruteDistances(pts, q);
    std::vector<double> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    const auto knn = tree.Knn(q, 7);
    ASSERT_EQ(knn.size(), 7u);
    for (std::size_t i = 0; i < knn.size(); ++i) {
      EXPECT_DOUBLE_EQ(knn[i].distance_sq, sorted[i]);
      EXPECT_DOUBLE_EQ(d[knn[i].index], sorted[i]);
    }
    // Bounded k-NN: the k nearest among the points strictly within the bound.
    for (double bound : {0.5, 1.0, 2.0, 100.0}) {
      std::array<Neighbor, 7> buffer;
      const std::size_t found = tree.Knn(q, std::span<Neighbor>(buffer), bound);
      const auto within =
          std::count_if(d.begin(), d.end(), [&](double x) { return x < bound * bound; });
      ASSERT_EQ(found, std::min<std::size_t>(7, static_cast<std::size_t>(within))) << bound;
      for (std::size_t i = 0; i < found; ++i) EXPECT_DOUBLE_EQ(buffer[i].distance_sq, sorted[i]);
    }
    const double radius = 1.5;
    const auto in = tree.Radius(q, radius);
    const auto expected =
        std::count_if(d.begin(), d.end(), [&](double x) { return x < radius * radius; });
    EXPECT_EQ(static_cast<long>(in.size()), expected);
    for (std::size_t i = 1; i < in.size(); ++i) EXPECT_LE(in[i - 1].distance_sq, in[i].distance_sq);
  }
}

/// Walls of samples 5 cm apart (a scan's or a map's points), some repeated exactly, and a
/// dense cluster: with QueryGrid::kBuild the bounded queries ICP makes go to the grid.
PointCloud2 WallPoints(std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.005);
  PointCloud2 pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(-5.0 + 0.05 * i, 2.0 + noise(rng));
  for (int i = 0; i < 200; ++i) pts.emplace_back(4.0 + noise(rng), -3.0 + 0.05 * i);
  for (int i = 0; i < 40; ++i) pts.push_back(pts[static_cast<std::size_t>(7 * i)]);  // repeats
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 60; ++i) pts.emplace_back(1.0 + u(rng), -1.0 + u(rng));
  return pts;
}

/// The k nearest strictly within `bound`, ties to the lower index.
std::vector<Neighbor> BruteKnn(const PointCloud2& pts, const Eigen::Vector2d& q, std::size_t k,
                               double bound) {
  std::vector<Neighbor> all;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = (pts[i] - q).squaredNorm();
    if (d < bound * bound) all.push_back({i, d});
  }
  std::sort(all.begin(), all.end(), [](const Neighbor& a, const Neighbor& b) {
    return a.distance_sq < b.distance_sq || (a.distance_sq == b.distance_sq && a.index < b.index);
  });
  if (all.size() > k) all.resize(k);
  return all;
}

TEST(KdTree2, BoundedQueriesOnWallsEqualBruteForce) {
  std::mt19937 rng(4);
  const PointCloud2 pts = WallPoints(rng);
  const KdTree2 tree(pts, 10, QueryGrid::kBuild);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-4.0, 8.0), near(-0.3, 0.3);
  std::vector<Eigen::Vector2d> queries;
  for (int i = 0; i < 400; ++i) queries.emplace_back(ux(rng), uy(rng));
  for (int i = 0; i < 400; ++i) {  // near the points, as ICP's queries are
    const Eigen::Vector2d& p = pts[static_cast<std::size_t>(i) % pts.size()];
    queries.emplace_back(p.x() + near(rng), p.y() + near(rng));
  }
  for (int i = 0; i < 40; ++i) queries.push_back(pts[static_cast<std::size_t>(7 * i)]);  // on one
  queries.emplace_back(1e6, -1e6);  // far outside
  for (const Eigen::Vector2d& q : queries) {
    for (double bound : {0.01, 0.04, 0.1, 0.3, 0.6, 1.0, 5.0}) {
      for (std::size_t k : {1u, 2u, 6u}) {
        const std::vector<Neighbor> expected = BruteKnn(pts, q, k, bound);
        std::array<Neighbor, 6> buffer;
        const std::size_t found = tree.Knn(q, std::span<Neighbor>(buffer.data(), k), bound);
        ASSERT_EQ(found, expected.size()) << q.transpose() << " bound " << bound << " k " << k;
        for (std::size_t i = 0; i < found; ++i) {
          EXPECT_EQ(buffer[i].distance_sq, expected[i].distance_sq) << i;
          // Among exact ties any index may come first, but it is one of the tied points.
          EXPECT_EQ((pts[buffer[i].index] - q).squaredNorm(), expected[i].distance_sq);
        }
      }
      const auto hit = tree.Nearest(q, bound);
      const std::vector<Neighbor> one = BruteKnn(pts, q, 1, bound);
      ASSERT_EQ(hit.has_value(), !one.empty());
      if (hit) {
        EXPECT_EQ(hit->distance_sq, one[0].distance_sq);
      }
    }
  }
}

TEST(KdTree2, EmptyAndTinyTrees) {
  const KdTree2 empty(PointCloud2{});
  EXPECT_TRUE(empty.empty());
  EXPECT_FALSE(empty.Nearest({0, 0}).has_value());
  EXPECT_TRUE(empty.Knn({0, 0}, 3).empty());
  EXPECT_TRUE(empty.Radius({0, 0}, 1.0).empty());
  const KdTree2 one(PointCloud2{{1.0, 2.0}});
  EXPECT_EQ(one.Knn({0, 0}, 3).size(), 1u);
  ASSERT_TRUE(one.Nearest({0, 0}).has_value());
  EXPECT_DOUBLE_EQ(one.Nearest({0, 0})->distance_sq, 5.0);
}

TEST(KdTree2, MovedTreeStillAnswers) {
  std::mt19937 rng(3);
  const PointCloud2 pts = RandomPoints(rng, 50);
  KdTree2 a(pts);
  KdTree2 b(std::move(a));
  const auto hit = b.Nearest(pts[7]);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->index, 7u);
}

}  // namespace
}  // namespace slam2d
