// SPDX-License-Identifier: MIT
#include "search_region.h"

#include <algorithm>
#include <cmath>

#include "motion_model.h"

namespace slam2d::pipeline {
namespace {

/// The largest eigenvalue of cov's position block, in closed form (a symmetric 2x2).
double LargestPositionVariance(const Eigen::Matrix3d& cov) {
  const double a = cov(0, 0), c = cov(1, 1), b = 0.5 * (cov(0, 1) + cov(1, 0));
  return std::max(0.0, 0.5 * (a + c) + std::hypot(0.5 * (a - c), b));
}

}  // namespace

void PathRegions::Compute(std::size_t cur, const ChainView& chain,
                          const std::vector<GraphLink>& links, const Eigen::Matrix3d& bound) {
  bound_ = bound;
  bound_sigma_ = ScaledPositionSigma(bound, 1.0);
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    epoch_ = 1;
  }
  if (stamp_.size() <= cur) {
    stamp_.resize(cur + 1, 0U);
    region_.resize(cur + 1);
    sigma_.resize(cur + 1);
  }
  const Pose2 T_cur = chain.pose(cur);
  const auto step = [&](std::size_t n) {
    return ChainStepCovariance(chain.pose(n), T_cur, chain.edge_cov(n));
  };
  // The chain back from cur: its covariance with each earlier keyframe held fixed.
  back_.assign(1, Eigen::Matrix3d::Zero());
  Eigen::Matrix3d acc = Eigen::Matrix3d::Zero();
  for (std::size_t m = cur; m > 0;) {
    acc += step(m);
    --m;
    const double sigma = std::sqrt(LargestPositionVariance(acc));
    if (sigma >= bound_sigma_) break;
    back_.push_back(acc);
    Offer(m, acc, sigma);
  }
  const std::size_t reach = cur + 1 - back_.size();  // the oldest keyframe back_ holds
  // Through each link whose `to` the chain back reaches, newest first, then along the chain
  // either way from its `from`.
  for (auto it = links.rbegin(); it != links.rend(); ++it) {
    if (it->to < reach) break;  // and all older links
    if (it->to > cur || it->from >= cur) continue;
    const Eigen::Matrix3d base =
        back_[cur - it->to] + ChainStepCovariance(chain.pose(it->to), T_cur, it->cov);
    if (!Offer(it->from, base, std::sqrt(LargestPositionVariance(base)))) continue;
    for (const int dir : {1, -1}) {
      acc = base;
      for (std::size_t k = it->from; dir > 0 ? k + 1 < cur : k > 0;) {
        // Crossing the chain edge into the later of the two keyframes.
        acc += step(dir > 0 ? k + 1 : k);
        k = dir > 0 ? k + 1 : k - 1;
        if (!Offer(k, acc, std::sqrt(LargestPositionVariance(acc)))) break;
      }
    }
  }
}

bool PathRegions::Offer(std::size_t k, const Eigen::Matrix3d& cov, double sigma) {
  if (!(sigma < bound_sigma_)) return false;
  if (Has(k) && sigma_[k] <= sigma) return false;
  stamp_[k] = epoch_;
  region_[k] = cov;
  sigma_[k] = sigma;
  return true;
}

const Eigen::Matrix3d& PathRegions::Of(std::size_t k) const { return Has(k) ? region_[k] : bound_; }

double PathRegions::SigmaOf(std::size_t k) const { return Has(k) ? sigma_[k] : bound_sigma_; }

}  // namespace slam2d::pipeline
