// SPDX-License-Identifier: MIT
// ReadGraph with the format given explicitly (kG2o).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "slam2d/core/graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".g2o");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::ReadGraph(path, slam2d::GraphFormat::kG2o); });
  return 0;
}
