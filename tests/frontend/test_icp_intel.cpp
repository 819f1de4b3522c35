// SPDX-License-Identifier: MIT
// ICP on consecutive scans of the real Intel log (odometry as the initial guess).
#include <gtest/gtest.h>

#include <variant>

#include "shared_data.h"
#include "slam2d/core/carmen.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {
namespace {

TEST(IcpIntel, ConsecutiveScansConvergeWithHighInlierRatio) {
  const auto path = testing::SharedData("carmen/intel.clf.gz");
  SLAM2D_REQUIRE_SHARED_FILE(path);
  CarmenReader reader(path.string());
  std::vector<LaserScan> scans;
  while (scans.size() < 400) {
    auto record = reader.Next();
    if (!record) break;
    if (auto* scan = std::get_if<LaserScan>(&*record)) scans.push_back(std::move(*scan));
  }
  ASSERT_EQ(scans.size(), 400u);
  int converged = 0, high_ratio = 0, consistent = 0;
  const int pairs = static_cast<int>(scans.size()) - 1;
  for (int i = 0; i < pairs; ++i) {
    const LaserScan& a = scans[static_cast<std::size_t>(i)];
    const LaserScan& b = scans[static_cast<std::size_t>(i) + 1];
    const PointCloud2 target = Preprocess(a), source = Preprocess(b);
    const Pose2 guess = a.odometry.between(b.odometry);  // T_a_b
    const IcpResult r = Align(source, KdTree2(target), guess);
    if (r.converged) ++converged;
    if (r.converged && r.inlier_ratio > 0.8) ++high_ratio;
    // Backward match from the forward result must come back to the same pose.
    const IcpResult back = Align(target, KdTree2(source), r.T_target_source.inverse());
    const Pose2 loop = r.T_target_source * back.T_target_source;
    if (loop.translation().norm() < 0.01 && std::abs(loop.theta()) < 0.005) ++consistent;
  }
  EXPECT_GE(converged, pairs * 98 / 100);
  EXPECT_GE(high_ratio, pairs * 90 / 100);
  EXPECT_GE(consistent, pairs * 90 / 100);  // 1 cm, 0.29 deg: sampling bias of 1-deg scans
  std::cout << "intel pairs " << pairs << " converged " << converged << " ratio>0.8 " << high_ratio
            << " fwd/bwd consistent " << consistent << "\n";
}

}  // namespace
}  // namespace slam2d
