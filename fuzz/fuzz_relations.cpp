// SPDX-License-Identifier: MIT
// ReadRelations (Kümmerle et al. relations files).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "slam2d/core/relations.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".relations");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::ReadRelations(path); });
  return 0;
}
