// SPDX-License-Identifier: MIT
#include "local_map.h"

#include <algorithm>
#include <limits>

namespace slam2d::pipeline {

LocalMap::LocalMap(const PipelineConfig& config)
    : options_(config.local_map),
      normal_neighbors_(config.tracking_icp.normal_neighbors),
      normal_radius_(config.tracking_icp.normal_radius),
      grid_radius_(config.tracking_recovery.map_radius),
      grid_options_(config.tracking_recovery.grid) {}

void LocalMap::Rebuild(const KeyframeGraph& graph) {
  const std::size_t n = graph.size();
  const std::size_t window = static_cast<std::size_t>(options_.keyframes);
  // This run's keyframes only: a resumed session's last ones lie wherever it ended.
  const std::size_t first = std::max(n > window ? n - window : 0, std::min(graph.first_of_run(), n - 1));
  normals_.reset();  // refers to the tree replaced next
  grid_.reset();
  tree_.emplace(graph.Merge(first, n - 1, Pose2(), std::numeric_limits<double>::infinity(),
                            options_.voxel_size, true));
  normals_.emplace(*tree_, normal_neighbors_, normal_radius_);
  newest_position_ = graph.pose(n - 1).translation();
  views_.clear();
  for (std::size_t k = first; k < n; ++k) views_.push_back({graph.pose(k), &graph[k].view});
}

const LikelihoodGrid& LocalMap::Grid() {
  if (!grid_) {
    PointCloud2 near;
    for (const auto& p : tree_->points()) {
      if ((p - newest_position_).squaredNorm() <= grid_radius_ * grid_radius_) near.push_back(p);
    }
    grid_ = BuildLikelihoodGrid(near, grid_options_);
  }
  return *grid_;
}

}  // namespace slam2d::pipeline
