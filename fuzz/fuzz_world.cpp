// SPDX-License-Identifier: MIT
// The simulator's world files: ParseWorld on the text (it validates the world too), and
// ReadWorld on the same bytes as a file.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "slam2d/sim/world.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::sim::ParseWorld(text, "fuzz.world"); });
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".world");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::sim::ReadWorld(path); });
  return 0;
}
