// SPDX-License-Identifier: MIT
// Process-wide allocator settings for programs built on slam2d.
#pragma once

namespace slam2d {

/// Asks glibc's malloc to keep freed memory for reuse instead of handing it back to the
/// kernel: blocks up to 32 MiB (glibc's limit) come from the heap (not from a fresh mmap each time) and the
/// heap is trimmed only above 512 MiB free. Every optimisation, scan match and map allocates
/// and frees buffers of the same sizes again and again; returned pages must be faulted in
/// anew, which on this project's VMs costs 11 us per 4 KiB page (bench/RESULTS.md): the
/// refaulting of a 3,500-node graph's buffers took longer than its factorisations. Call once
/// at the start of main(); programs own this policy, libraries never set it. A no-op where
/// the C library is not glibc.
void RetainFreedMemory();

}  // namespace slam2d
