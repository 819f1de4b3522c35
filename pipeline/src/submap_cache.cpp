// SPDX-License-Identifier: MIT
#include "submap_cache.h"

#include <algorithm>

#include "loop_match.h"

namespace slam2d::pipeline {

const LikelihoodGrid& CandidateTarget::grid() {
  if (!grid_) grid_ = BuildLikelihoodGrid(tree_.points(), grid_options_);
  return *grid_;
}

SubmapCache::SubmapCache(const LoopClosureOptions& options, double voxel_size, std::size_t capacity)
    : options_(options), voxel_size_(voxel_size), capacity_(std::max<std::size_t>(capacity, 1)) {}

CandidateTarget& SubmapCache::Get(const KeyframeGraph& graph, std::size_t center,
                                  const SubmapExtent& extent) {
  const auto [first, last] = SubmapRange(graph, center, options_, extent);
  const std::uint64_t version = graph.pose_version();
  ++clock_;
  for (Slot& s : slots_) {
    if (s.center == center && s.first == first && s.last == last && s.version == version) {
      s.used = clock_;
      return *s.target;
    }
  }
  Slot* slot = nullptr;
  if (slots_.size() < capacity_) {
    slot = &slots_.emplace_back();
  } else {
    slot = &*std::min_element(slots_.begin(), slots_.end(),
                              [](const Slot& a, const Slot& b) { return a.used < b.used; });
  }
  slot->target.reset();  // the old target's memory goes before the new one is built
  slot->target = std::make_unique<CandidateTarget>(
      CandidateSubmap(graph, center, options_, voxel_size_, extent), options_.grid);
  slot->center = center;
  slot->first = first;
  slot->last = last;
  slot->version = version;
  slot->used = clock_;
  return *slot->target;
}

}  // namespace slam2d::pipeline
