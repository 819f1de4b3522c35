// SPDX-License-Identifier: MIT
// CarmenReader: streams every record, catching each ParseError and going on with the next
// line (the documented way to skip bad lines), then InferFlaserMaxRange on the same file.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_common.h"
#include "slam2d/core/carmen.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".clf");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] {
    slam2d::CarmenReader reader(path);
    // Each call consumes at least one line, so this ends; the bound catches a reader that
    // stops advancing after an error.
    for (std::size_t calls = 0;; ++calls) {
      if (calls > size + 2) {
        std::fprintf(stderr, "fuzz: CarmenReader does not advance\n");
        std::abort();
      }
      try {
        if (!reader.Next()) break;
      } catch (const slam2d::ParseError&) {
      }
    }
  });
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::InferFlaserMaxRange(path, 50); });
  return 0;
}
