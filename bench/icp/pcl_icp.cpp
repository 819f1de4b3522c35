// SPDX-License-Identifier: MIT
#include "pcl_icp.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "slam2d/frontend/kd_tree.h"

namespace slam2d::bench {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// pcl::search::KdTree whose 1-NN query goes to slam2d's nanoflann tree (no FLANN, no OpenMP).
class NanoflannSearch : public pcl::search::KdTree<pcl::PointXYZ> {
 public:
  NanoflannSearch() : pcl::search::KdTree<pcl::PointXYZ>(false) {}
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override {
    input_ = cloud;
    indices_ = indices;
    PointCloud2 pts;
    pts.reserve(cloud->size());
    for (const auto& p : *cloud) pts.emplace_back(p.x, p.y);
    tree_ = std::make_unique<KdTree2>(std::move(pts));
  }
  int nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    k_indices.clear();
    k_sqr_distances.clear();
    for (const Neighbor& n : tree_->Knn({point.x, point.y}, static_cast<std::size_t>(k))) {
      k_indices.push_back(static_cast<pcl::index_t>(n.index));
      k_sqr_distances.push_back(static_cast<float>(n.distance_sq));
    }
    return static_cast<int>(k_indices.size());
  }

 private:
  std::unique_ptr<KdTree2> tree_;
};

Cloud::Ptr ToPcl(const PointCloud2& points) {
  auto cloud = std::make_shared<Cloud>();
  cloud->reserve(points.size());
  for (const auto& p : points)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  return cloud;
}

}  // namespace

struct PclIcp::Impl {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  Cloud aligned;
};

PclIcp::PclIcp(const PclIcpSettings& s) : impl_(std::make_unique<Impl>()) {
  auto& icp = impl_->icp;
  icp.setMaxCorrespondenceDistance(s.max_correspondence_distance);
  icp.setMaximumIterations(s.max_iterations);
  icp.setTransformationEpsilon(s.translation_epsilon * s.translation_epsilon);
  icp.setTransformationRotationEpsilon(std::cos(s.rotation_epsilon));
  icp.setEuclideanFitnessEpsilon(s.relative_error_epsilon);
  if (s.nanoflann_search) icp.setSearchMethodTarget(std::make_shared<NanoflannSearch>(), false);
}

PclIcp::~PclIcp() = default;

PclIcpOutcome PclIcp::Align(const PointCloud2& source, const PointCloud2& target,
                            const Pose2& guess) {
  auto& icp = impl_->icp;
  icp.setInputSource(ToPcl(source));
  icp.setInputTarget(ToPcl(target));
  Eigen::Matrix4f guess4 = Eigen::Matrix4f::Identity();
  guess4.topLeftCorner<2, 2>() = guess.rotation().cast<float>();
  guess4(0, 3) = static_cast<float>(guess.x());
  guess4(1, 3) = static_cast<float>(guess.y());
  icp.align(impl_->aligned, guess4);
  const Eigen::Matrix4f T = icp.getFinalTransformation();
  PclIcpOutcome out;
  out.converged = icp.hasConverged();
  out.T_target_source = Pose2(T(0, 3), T(1, 3), std::atan2(T(1, 0), T(0, 0)));
  return out;
}

}  // namespace slam2d::bench
