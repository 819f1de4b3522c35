// SPDX-License-Identifier: MIT
// The benches' main(): the process's allocator policy, then the bench, errors to stderr.
#pragma once

#include <cstdio>
#include <exception>

#include "slam2d/core/process_memory.h"

namespace slam2d::bench {

/// Calls RetainFreedMemory(), runs `bench_main` and turns an exception into "NAME: error: ..."
/// on stderr and exit status 1.
template <class Main>
int RunBenchMain(const char* name, Main bench_main, int argc, char** argv) {
  RetainFreedMemory();
  try {
    return bench_main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace slam2d::bench
