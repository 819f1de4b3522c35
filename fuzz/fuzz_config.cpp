// SPDX-License-Identifier: MIT
// The pipeline's YAML config (ReadPipelineConfig of the config library).
#include <cstddef>
#include <cstdint>

#include "fuzz_common.h"
#include "slam2d/config/pipeline_config_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = slam2d::fuzz::WriteInput(data, size, ".yaml");
  slam2d::fuzz::ExpectOnlySlam2dErrors([&] { (void)slam2d::ReadPipelineConfig(path); });
  return 0;
}
