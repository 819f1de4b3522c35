// SPDX-License-Identifier: MIT
// The CDR decoders on one payload: the input is decoded as a sensor_msgs/LaserScan, a
// nav_msgs/Odometry and a tf2_msgs/TFMessage in turn; only slam2d::Error may escape.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "cdr.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view payload(reinterpret_cast<const char*>(data), size);
  static const std::string file = "fuzz input", topic = "/fuzz";
  const slam2d::bag::CdrSource source{file, 0, topic};
  slam2d::fuzz::ExpectOnlySlam2dErrors(
      [&] { (void)slam2d::bag::DecodeLaserScan(payload, source); });
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::bag::DecodeOdometry(payload, source); });
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] {
    std::vector<slam2d::bag::TransformMessage> out;
    slam2d::bag::DecodeTfMessage(payload, source, false, out);
  });
  return 0;
}
