// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>
#include <new>  // any C++ library header brings in glibc's __GLIBC__

#include "slam2d/core/process_memory.h"

#if defined(__SANITIZE_ADDRESS__)
#define SLAM2D_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SLAM2D_ASAN 1
#endif
#endif

namespace slam2d {
namespace {

long MinorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/// Page faults taken by allocating, touching and freeing `bytes`.
long FaultsOfOneRound(std::size_t bytes) {
  const long before = MinorFaults();
  auto* p = static_cast<volatile char*>(std::malloc(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 1;
  std::free(const_cast<char*>(p));
  return MinorFaults() - before;
}

TEST(ProcessMemory, FreedBuffersAreReusedWithoutNewPageFaults) {
#if !defined(__GLIBC__) || defined(SLAM2D_ASAN)
  GTEST_SKIP() << "glibc's own malloc only (AddressSanitizer replaces it)";
#endif
  RetainFreedMemory();
  constexpr std::size_t kBytes = 16u << 20;  // 4096 pages
  FaultsOfOneRound(kBytes);                  // the first round faults its pages in
  const long again = FaultsOfOneRound(kBytes);
  // Without the setting the 16 MiB block is a fresh mmap each time: ~4096 faults per round.
  EXPECT_LT(again, 400) << "the freed block went back to the kernel";
}

}  // namespace
}  // namespace slam2d
