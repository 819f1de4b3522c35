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
