// SPDX-License-Identifier: MIT
// The figure layout: ticks against a brute-force search of the 1-2-5 steps, tick labels, the
// pixel mapping worked out from the documented margins, equal aspect, and histograms against
// counting each bin by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "slam2d/core/error.h"
#include "slam2d/eval/figure.h"

namespace slam2d {
namespace {

FigureSeries Series(std::vector<Eigen::Vector2d> points, std::string label = "",
                    Rgb color = {0, 0, 0}, double width = 1.5) {
  FigureSeries s;
  s.points = std::move(points);
  s.label = std::move(label);
  s.color = color;
  s.line_width_px = width;
  return s;
}

TEST(Figure, TicksUseTheSmallestNiceStepAtLeastTheTargetSpacing) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(-1e3, 1e3), log_span(-3, 4);
  for (int trial = 0; trial < 500; ++trial) {
    const double span = std::pow(10.0, log_span(rng)), lo = centre(rng), hi = lo + span;
    const int target = 2 + trial % 9;
    const std::vector<double> ticks = NiceTicks(lo, hi, target);
    // Brute force: the steps m * 10^k, m in {1, 2, 5}, ascending; the smallest one >= span /
    // target, then finer ones until at least two of its multiples lie in [lo, hi].
    std::vector<double> steps;
    for (int k = -8; k <= 8; ++k) {
      for (double m : {1.0, 2.0, 5.0}) steps.push_back(m * std::pow(10.0, k));
    }
    std::size_t i0 = 0;
    while (steps[i0] < span / target * (1 - 1e-12)) ++i0;
    auto multiples = [&](double step) {
      return std::floor(hi / step + 1e-9) - std::ceil(lo / step - 1e-9) + 1;
    };
    while (multiples(steps[i0]) < 2) --i0;
    const double best = steps[i0];
    ASSERT_GE(ticks.size(), 2u) << lo << " " << hi;
    for (std::size_t i = 0; i < ticks.size(); ++i) {
      EXPECT_GE(ticks[i], lo - 1e-9 * best);
      EXPECT_LE(ticks[i], hi + 1e-9 * best);
      EXPECT_NEAR(std::remainder(ticks[i], best), 0.0, 1e-6 * best);
      if (i > 0) {
        EXPECT_NEAR(ticks[i] - ticks[i - 1], best, 1e-9 * best);
      }
    }
    // No multiple of the step inside [lo, hi] is missing.
    EXPECT_LT(ticks.front() - best, lo + 1e-9 * best);
    EXPECT_GT(ticks.back() + best, hi - 1e-9 * best);
  }
}

TEST(Figure, TickLabelsShowAsManyDecimalsAsTheStep) {
  EXPECT_EQ(TickLabel(10, 5), "10");
  EXPECT_EQ(TickLabel(0.5, 0.5), "0.5");
  EXPECT_EQ(TickLabel(-2, 1), "-2");
  EXPECT_EQ(TickLabel(0.25, 0.05), "0.25");
  EXPECT_EQ(TickLabel(-1e-17, 0.2), "0.0");
}

TEST(Figure, FixedLimitsMapToThePlotAreaInsideTheMargins) {
  Figure f;
  f.width = 500;
  f.height = 400;
  f.x_limits = Range{-2, 8};
  f.y_limits = Range{0, 4};
  f.series.push_back(Series({{0, 0}}));
  const FigureLayout l = LayoutFigure(f);
  // Margins: 80 left, 24 right, 48 top, 64 bottom.
  EXPECT_DOUBLE_EQ(l.left, 80);
  EXPECT_DOUBLE_EQ(l.right, 476);
  EXPECT_DOUBLE_EQ(l.top, 48);
  EXPECT_DOUBLE_EQ(l.bottom, 336);
  const Eigen::Vector2d p = l.ToPixel({3, 1});
  EXPECT_NEAR(p.x(), 80 + 0.5 * 396, 1e-9);
  EXPECT_NEAR(p.y(), 336 - 0.25 * 288, 1e-9);
}

TEST(Figure, EqualAspectKeepsTheDataAndOneScale) {
  Figure f;
  f.equal_aspect = true;
  f.series.push_back(Series({{0, 0}, {100, 1}, {50, -3}}));
  const FigureLayout l = LayoutFigure(f);
  const double sx = (l.right - l.left) / (l.x.hi - l.x.lo);
  const double sy = (l.bottom - l.top) / (l.y.hi - l.y.lo);
  EXPECT_NEAR(sx, sy, 1e-9 * sx);
  EXPECT_LT(l.x.lo, 0);
  EXPECT_GT(l.x.hi, 100);
  EXPECT_LT(l.y.lo, -3);
  EXPECT_GT(l.y.hi, 1);
}

TEST(Figure, RejectsNothingToDrawAndBadSizes) {
  Figure f;
  EXPECT_THROW(LayoutFigure(f), Error);
  f.series.push_back(Series({{NAN, 1}}));
  EXPECT_THROW(LayoutFigure(f), Error);
  f.series[0].points = {{1, 1}};
  f.width = 10;
  EXPECT_THROW(LayoutFigure(f), Error);
}

TEST(Figure, HistogramCountsEveryValueInItsBin) {
  std::mt19937 rng(3);
  std::gamma_distribution<double> d(2.0, 0.1);
  std::vector<double> v(997);
  for (double& x : v) x = d(rng);
  const Histogram h = ComputeHistogram(v, 17);
  ASSERT_EQ(h.counts.size(), 17u);
  const double lo = *std::min_element(v.begin(), v.end());
  const double hi = *std::max_element(v.begin(), v.end());
  EXPECT_DOUBLE_EQ(h.lo, lo);
  EXPECT_NEAR(h.bin_width * 17, hi - lo, 1e-12);
  std::size_t total = 0;
  for (std::size_t b = 0; b < 17; ++b) {
    const double a = lo + b * (hi - lo) / 17, z = lo + (b + 1) * (hi - lo) / 17;
    std::size_t n = 0;
    for (double x : v) n += (x >= a && x < z) || (b == 16 && x == hi);
    EXPECT_NEAR(static_cast<double>(h.counts[b]), static_cast<double>(n), 0.0) << b;
    total += h.counts[b];
  }
  EXPECT_EQ(total, v.size());
  const Histogram one = ComputeHistogram({2.5, 2.5}, 10);
  ASSERT_EQ(one.counts.size(), 1u);
  EXPECT_EQ(one.counts[0], 2u);
  EXPECT_DOUBLE_EQ(one.lo, 2.0);
}

}  // namespace
}  // namespace slam2d
