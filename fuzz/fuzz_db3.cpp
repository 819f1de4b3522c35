// SPDX-License-Identifier: MIT
// The rosbag2 SQLite reader (libsqlite3 on a mutated database file), the CDR decoders and the
// scan assembler on one input: the bag's scans are read to the end; only slam2d::Error may
// escape.
#include <cstddef>
#include <cstdint>

#include "bag_scan_reader.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".db3");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] {
    slam2d::bag::BagScanReader reader(slam2d::bag::OpenDb3Bag(path), {});
    while (reader.Next()) {
    }
  });
  return 0;
}
