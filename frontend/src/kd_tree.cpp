// SPDX-License-Identifier: MIT
#include "slam2d/frontend/kd_tree.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <nanoflann.hpp>

#include "nearest_grid.h"

namespace slam2d {
namespace {

/// nanoflann's dataset interface over a PointCloud2.
struct CloudAdaptor {
  const PointCloud2* points = nullptr;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return (*points)[i][static_cast<Eigen::Index>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};

using Index =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                        CloudAdaptor, 2, std::size_t>;

/// Bounded queries go to the grid while their bound spans at most this many of its cells (the
/// rings searched grow with it); wider or unbounded ones descend the tree.
constexpr double kGridMaxBoundCells = 6.0;
/// The grid's cells are at most this many per point (plus a floor for small sets), so its
/// memory stays proportional to the points.
constexpr std::size_t kGridCellsPerPoint = 4;
constexpr std::size_t kGridMinCells = 4096;
/// The most neighbours one bounded query asks of the grid (ICP asks 2, normals 6).
constexpr std::size_t kGridMaxK = 32;

}  // namespace

struct KdTree2::Impl {
  Impl(PointCloud2 pts, std::size_t leaf_size)
      : points(std::move(pts)),
        adaptor{&points},
        index(2, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size)) {}
  PointCloud2 points;
  CloudAdaptor adaptor;
  Index index;
  std::optional<detail::NearestGrid> grid;  ///< absent for small or unbucketable sets

  /// Whether a query bounded by max_distance (m) for k neighbours goes to the grid.
  bool UsesGrid(double max_distance, std::size_t k) const {
    return grid && k <= kGridMaxK && max_distance <= kGridMaxBoundCells * grid->cell();
  }
};

KdTree2::KdTree2(PointCloud2 points, std::size_t leaf_size, QueryGrid grid_choice)
    : impl_(std::make_unique<Impl>(std::move(points), leaf_size == 0 ? 1 : leaf_size)) {
  if (grid_choice == QueryGrid::kNone) return;
  // The tree (this, its grid still absent) finds the points' spacing.
  impl_->grid = detail::NearestGrid::Build(
      impl_->points, *this, kGridCellsPerPoint * impl_->points.size() + kGridMinCells);
}
KdTree2::~KdTree2() = default;
KdTree2::KdTree2(KdTree2&&) noexcept = default;
KdTree2& KdTree2::operator=(KdTree2&&) noexcept = default;

const PointCloud2& KdTree2::points() const { return impl_->points; }

std::optional<Neighbor> KdTree2::Nearest(const Eigen::Vector2d& query, double max_distance) const {
  if (impl_->points.empty() || !(max_distance > 0.0)) return std::nullopt;
  if (impl_->UsesGrid(max_distance, 1)) {
    std::array<Neighbor, 1> hit;
    if (impl_->grid->Knn(query, std::span<Neighbor>(hit), max_distance) == 0) return std::nullopt;
    return hit[0];
  }
  std::size_t index = 0;
  double distance_sq = 0.0;
  nanoflann::KNNResultSet<double, std::size_t> result(1);
  result.init(&index, &distance_sq);
  // Seeding the worst distance with the gate prunes the search to the gate's radius.
  distance_sq = max_distance * max_distance;
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams(32, 0.0f, false));
  if (result.size() == 0) return std::nullopt;
  return Neighbor{index, distance_sq};
}

std::vector<Neighbor> KdTree2::Knn(const Eigen::Vector2d& query, std::size_t k) const {
  k = std::min(k, impl_->points.size());
  std::vector<Neighbor> out;
  if (k == 0) return out;
  std::vector<std::size_t> indices(k);
  std::vector<double> dists(k);
  nanoflann::KNNResultSet<double, std::size_t> result(k);
  result.init(indices.data(), dists.data());
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  out.reserve(result.size());
  for (std::size_t i = 0; i < result.size(); ++i) out.push_back({indices[i], dists[i]});
  return out;
}

std::size_t KdTree2::Knn(const Eigen::Vector2d& query, std::span<Neighbor> out,
                         double max_distance) const {
  constexpr std::size_t kMaxStack = 32;
  const std::size_t k = std::min(out.size(), impl_->points.size());
  if (k == 0) return 0;
  if (impl_->UsesGrid(max_distance, k)) return impl_->grid->Knn(query, out.first(k), max_distance);
  if (k > kMaxStack) {
    const auto found = Knn(query, k);
    std::copy(found.begin(), found.end(), out.begin());
    return found.size();
  }
  std::size_t indices[kMaxStack];
  double dists[kMaxStack];
  nanoflann::KNNResultSet<double, std::size_t> result(k);
  result.init(indices, dists);
  // As in Nearest: a finite worst distance prunes the search to the radius from the start;
  // it stays the bound until k points closer than it are found.
  if (std::isfinite(max_distance)) dists[k - 1] = max_distance * max_distance;
  impl_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  for (std::size_t i = 0; i < result.size(); ++i) out[i] = {indices[i], dists[i]};
  return result.size();
}

std::vector<Neighbor> KdTree2::Radius(const Eigen::Vector2d& query, double radius) const {
  std::vector<Neighbor> out;
  if (impl_->points.empty() || !(radius > 0.0)) return out;
  std::vector<std::pair<std::size_t, double>> hits;
  impl_->index.radiusSearch(query.data(), radius * radius, hits,
                            nanoflann::SearchParams(32, 0.0f, true));
  out.reserve(hits.size());
  for (const auto& [i, d] : hits) out.push_back({i, d});
  return out;
}

}  // namespace slam2d
