// SPDX-License-Identifier: MIT
#include "slam2d/core/process_memory.h"

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

namespace slam2d {

void RetainFreedMemory() {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD) && defined(M_TRIM_THRESHOLD)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
#endif
}

}  // namespace slam2d
