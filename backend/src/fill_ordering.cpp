// SPDX-License-Identifier: MIT
#include "fill_ordering.h"

#include <amd.h>
#include <cholmod.h>

#include <algorithm>
#include <string>
#include <utility>

#include "slam2d/core/error.h"

namespace slam2d::detail {
namespace {

/// A cholmod_common started and finished with the object, quiet.
struct Common {
  cholmod_common c{};
  Common() {
    cholmod_start(&c);
    c.print = 0;
    c.error_handler = nullptr;
  }
  ~Common() { cholmod_finish(&c); }
  Common(const Common&) = delete;
  Common& operator=(const Common&) = delete;
};

/// The block graph as a CHOLMOD pattern matrix (upper triangle, symmetric).
struct PatternMatrix {
  cholmod_common* c;
  cholmod_sparse* a = nullptr;
  PatternMatrix(const BlockPattern& bp, cholmod_common* common) : c(common) {
    const auto nb = bp.col_ptr.size() - 1;
    a = cholmod_allocate_sparse(nb, nb, bp.row_idx.size(), /*sorted=*/1, /*packed=*/1,
                                /*stype=*/1, CHOLMOD_PATTERN, c);
    if (a == nullptr) throw Error("CHOLMOD could not allocate the block graph");
    std::copy(bp.col_ptr.begin(), bp.col_ptr.end(), static_cast<int*>(a->p));
    std::copy(bp.row_idx.begin(), bp.row_idx.end(), static_cast<int*>(a->i));
  }
  ~PatternMatrix() { cholmod_free_sparse(&a, c); }
  PatternMatrix(const PatternMatrix&) = delete;
  PatternMatrix& operator=(const PatternMatrix&) = delete;
};

int BlockCount(const BlockPattern& bp) { return static_cast<int>(bp.col_ptr.size()) - 1; }

}  // namespace

std::vector<int> BlockAmd(const BlockPattern& bp, double* multiply_subtracts) {
  const int nb = BlockCount(bp);
  std::vector<int> bperm(static_cast<std::size_t>(nb));
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  if (amd_order(nb, bp.col_ptr.data(), bp.row_idx.data(), bperm.data(), control, info) < AMD_OK) {
    throw Error("AMD ordering failed");
  }
  if (multiply_subtracts != nullptr) *multiply_subtracts = info[AMD_NMULTSUBS_LDL];
  return bperm;
}

std::vector<int> BlockNestedDissection(const BlockPattern& bp) {
  Common common;
  PatternMatrix a(bp, &common.c);
  std::vector<int> bperm(static_cast<std::size_t>(BlockCount(bp)));
  if (!cholmod_metis(a.a, nullptr, 0, /*postorder=*/1, bperm.data(), &common.c)) {
    throw Error("METIS nested dissection failed (CHOLMOD status " +
                std::to_string(common.c.status) + ")");
  }
  return bperm;
}

bool IsPermutation(const std::vector<int>& perm, int n) {
  if (perm.size() != static_cast<std::size_t>(n)) return false;
  std::vector<char> seen(perm.size(), 0);
  for (int k : perm) {
    if (k < 0 || k >= n || seen[k]) return false;
    seen[k] = 1;
  }
  return true;
}

double BlockOrderingFlops(const BlockPattern& bp, const std::vector<int>& perm, int block) {
  const int nb = BlockCount(bp);
  if (nb == 0) return 0.0;
  Common common;
  PatternMatrix a(bp, &common.c);
  const auto n = static_cast<std::size_t>(nb);
  std::vector<int> p(perm), parent(n), post(n), count(n), first(n), level(n);
  if (!cholmod_analyze_ordering(a.a, CHOLMOD_GIVEN, p.data(), nullptr, 0, parent.data(),
                                post.data(), count.data(), first.data(), level.data(),
                                &common.c)) {
    throw Error("CHOLMOD could not analyse an ordering");
  }
  // A block column of c blocks: c - 1 full blocks and a triangular diagonal one, `block`
  // scalar columns of heights block * c, block * c - 1, ...
  double flops = 0.0;
  for (int c : count) {
    for (int k = 0; k < block; ++k) {
      const double height = static_cast<double>(block) * c - k;
      flops += height * height;
    }
  }
  return flops;
}

BlockOrdering ChooseBlockOrdering(const BlockPattern& bp, FillOrdering requested, int block) {
  BlockOrdering out;
  if (BlockCount(bp) == 0) return out;
  if (requested == FillOrdering::kNestedDissection) {
    out.perm = BlockNestedDissection(bp);
    out.ordering = FillOrdering::kNestedDissection;
    return out;
  }
  double multiply_subtracts = 0.0;  // AMD's count for the block graph as a scalar matrix
  out.perm = BlockAmd(bp, &multiply_subtracts);
  out.ordering = FillOrdering::kAmd;
  if (requested == FillOrdering::kAmd) return out;
  // A block column of c blocks costs about 2 block^3 times the c^2 / 2 pairs AMD counts for a
  // scalar one: below the threshold by that estimate, the exact count is not worth its cost
  // (every re-optimisation of the pipeline's growing graph orders it anew).
  const double b3 = static_cast<double>(block) * block * block;
  if (2.0 * b3 * multiply_subtracts < 0.5 * kNestedDissectionMinFlops) return out;
  const double amd_flops = BlockOrderingFlops(bp, out.perm, block);
  if (amd_flops < kNestedDissectionMinFlops) return out;
  std::vector<int> nd = BlockNestedDissection(bp);
  if (BlockOrderingFlops(bp, nd, block) < amd_flops) {
    out.perm = std::move(nd);
    out.ordering = FillOrdering::kNestedDissection;
  }
  return out;
}

}  // namespace slam2d::detail
