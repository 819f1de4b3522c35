// SPDX-License-Identifier: MIT
// Runs slam2d's pipeline on the first scans of a CARMEN log and compares the last pose with
// the ground truth: `slam2d_consumer LOG GROUNDTRUTH.tum [SCANS]`. Prints
// "consumer: N scans, K keyframes, error E m" and exits 1 when E > 0.1 m.
#include <cstdlib>
#include <iostream>
#include <string>
#include <variant>

#include "slam2d/core/carmen.h"
#include "slam2d/core/trajectory.h"
#include "slam2d/pipeline/slam_pipeline.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: slam2d_consumer LOG GROUNDTRUTH.tum [SCANS]\n";
    return 2;
  }
  const std::size_t max_scans = argc > 3 ? std::stoul(argv[3]) : 300;
  try {
    slam2d::CarmenReader reader(argv[1]);
    slam2d::SlamPipeline pipeline;
    while (pipeline.stats().scans < max_scans) {
      const auto record = reader.Next();
      if (!record) break;
      if (const auto* scan = std::get_if<slam2d::LaserScan>(&*record)) pipeline.AddScan(*scan);
    }
    pipeline.Finish();
    const slam2d::Trajectory estimate = pipeline.trajectory();
    const slam2d::Trajectory truth = slam2d::ReadTum(argv[2]);
    const auto at = slam2d::PoseAt(truth, estimate.back().timestamp);
    if (!at) throw std::runtime_error("no ground truth at the last scan's stamp");
    // The motion from the first scan to the last, in the first scan's frame, in both.
    const slam2d::Pose2 first_truth = *slam2d::PoseAt(truth, estimate.front().timestamp);
    const slam2d::Pose2 moved_truth = first_truth.inverse() * *at;
    const slam2d::Pose2 moved = estimate.front().pose.inverse() * estimate.back().pose;
    const double error = (moved.translation() - moved_truth.translation()).norm();
    std::cout << "consumer: " << estimate.size() << " scans, " << pipeline.stats().keyframes
              << " keyframes, error " << error << " m\n";
    return error <= 0.1 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
