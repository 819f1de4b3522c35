// SPDX-License-Identifier: MIT
#include "search_region.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

#include "motion_model.h"

namespace slam2d::pipeline {
void PathRegions::Grow(std::size_t cur, const std::vector<GraphLink>& links) {
  if (stamp_.size() <= cur) {
    stamp_.resize(cur + 1, 0U);
    done_.resize(cur + 1, 0U);
    region_.resize(cur + 1);
    trace_.resize(cur + 1);
    sigma_.resize(cur + 1);
  }
  for (; links_seen_ < links.size(); ++links_seen_) {
    const GraphLink& l = links[links_seen_];
    const std::size_t hi = std::max(l.from, l.to);
    if (links_at_.size() <= hi) links_at_.resize(hi + 1);
    links_at_[l.from].push_back(static_cast<std::uint32_t>(links_seen_));
    links_at_[l.to].push_back(static_cast<std::uint32_t>(links_seen_));
  }
}

void PathRegions::Compute(std::size_t cur, const ChainView& chain,
                          const std::vector<GraphLink>& links, const Eigen::Matrix3d& bound) {
  bound_ = bound;
  bound_sigma_ = std::sqrt(LargestPositionVariance(bound));
  if (links.size() < links_seen_) {  // another graph: start over
    links_at_.clear();
    links_seen_ = 0;
  }
  Grow(cur, links);
  if (++epoch_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0U);
    epoch_ = 1;
  }
  const double bound_variance = bound_sigma_ * bound_sigma_;
  const Pose2 T_cur = chain.pose(cur);
  using Entry = std::pair<double, std::size_t>;  // (trace, keyframe)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  // Reaching keyframe `to` from `from` over an edge whose covariance `cov` is in `pivot`'s
  // frame: what it adds to cur's covariance with `to` held fixed.
  const auto relax = [&](std::size_t from, std::size_t to, std::size_t pivot,
                         const Eigen::Matrix3d& cov) {
    if (to > cur || (Has(to) && done_[to])) return;
    const Eigen::Matrix3d acc =
        region_[from] + ChainStepCovariance(chain.pose(pivot), T_cur, cov);
    const double trace = acc(0, 0) + acc(1, 1);
    if (Has(to) && trace_[to] <= trace) return;
    const double variance = LargestPositionVariance(acc);
    if (!(variance < bound_variance)) return;
    stamp_[to] = epoch_;
    done_[to] = 0;
    region_[to] = acc;
    trace_[to] = trace;
    sigma_[to] = std::sqrt(variance);
    open.emplace(trace, to);
  };
  stamp_[cur] = epoch_;
  done_[cur] = 0;
  region_[cur].setZero();
  trace_[cur] = sigma_[cur] = 0.0;
  open.emplace(0.0, cur);
  while (!open.empty()) {
    const auto [trace, k] = open.top();
    open.pop();
    if (done_[k] || trace > trace_[k]) continue;  // reached more cheaply since
    done_[k] = 1;
    if (k > 0) relax(k, k - 1, k, chain.edge_cov(k));  // the chain edge into k
    if (k < cur) relax(k, k + 1, k + 1, chain.edge_cov(k + 1));
    if (k < links_at_.size()) {
      for (const std::uint32_t i : links_at_[k]) {
        const GraphLink& l = links[i];
        relax(k, l.from == k ? l.to : l.from, l.to, l.cov);
      }
    }
  }
}

const Eigen::Matrix3d& PathRegions::Of(std::size_t k) const { return Has(k) ? region_[k] : bound_; }

double PathRegions::SigmaOf(std::size_t k) const { return Has(k) ? sigma_[k] : bound_sigma_; }

}  // namespace slam2d::pipeline
