// SPDX-License-Identifier: MIT
// ReadTum (TUM trajectories), then PoseAt on the result when it is sorted.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "slam2d/core/trajectory.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".tum");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] {
    const slam2d::Trajectory t = slam2d::ReadTum(path);
    const auto by_stamp = [](const slam2d::StampedPose& a, const slam2d::StampedPose& b) {
      return a.timestamp < b.timestamp;
    };
    if (!t.empty() && std::is_sorted(t.begin(), t.end(), by_stamp)) {
      (void)slam2d::PoseAt(t, 0.5 * (t.front().timestamp + t.back().timestamp));
    }
  });
  return 0;
}
