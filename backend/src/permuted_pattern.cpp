// SPDX-License-Identifier: MIT
#include "permuted_pattern.h"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace slam2d::detail {
namespace {

std::vector<int> Inverse(const std::vector<int>& perm) {
  std::vector<int> inverse(perm.size());
  for (std::size_t k = 0; k < perm.size(); ++k) inverse[perm[k]] = static_cast<int>(k);
  return inverse;
}

}  // namespace

BlockPattern BlockPatternOf(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                            int block) {
  const int nb = n / block;
  BlockPattern bp;
  bp.col_ptr.assign(static_cast<std::size_t>(nb) + 1, 0);
  bp.row_idx.reserve(static_cast<std::size_t>(col_ptr[n] / (block * block) + nb));
  std::vector<int> seen(static_cast<std::size_t>(nb), -1);
  for (int cb = 0; cb < nb; ++cb) {
    const std::size_t first = bp.row_idx.size();
    seen[cb] = cb;
    bp.row_idx.push_back(cb);
    for (int c = cb * block; c < (cb + 1) * block; ++c) {
      for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
        const int rb = row_idx[k] / block;
        if (seen[rb] != cb) {
          seen[rb] = cb;
          bp.row_idx.push_back(rb);
        }
      }
    }
    std::sort(bp.row_idx.begin() + static_cast<std::ptrdiff_t>(first), bp.row_idx.end());
    bp.col_ptr[cb + 1] = static_cast<int>(bp.row_idx.size());
  }
  return bp;
}

std::vector<int> ExpandBlockPermutation(const std::vector<int>& block_perm, int block) {
  std::vector<int> perm(block_perm.size() * static_cast<std::size_t>(block));
  for (std::size_t k = 0; k < block_perm.size(); ++k) {
    for (int d = 0; d < block; ++d) perm[k * block + d] = block_perm[k] * block + d;
  }
  return perm;
}

PermutedPattern PermuteUpper(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                             const std::vector<int>& perm) {
  const std::vector<int> inverse = Inverse(perm);
  const auto nnz = static_cast<std::size_t>(col_ptr[n]);
  PermutedPattern out;
  std::vector<int>& p = out.col_ptr;
  std::vector<int>& rows = out.row_idx;
  // Count the entries per new column, place them, then sort each (short) column by row.
  p.assign(static_cast<std::size_t>(n) + 1, 0);
  rows.assign(nnz, 0);
  for (int j = 0; j < n; ++j) {
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      ++p[std::max(inverse[row_idx[k]], inverse[j]) + 1];
    }
  }
  for (int j = 0; j < n; ++j) p[j + 1] += p[j];
  std::vector<int> next(p.begin(), p.end() - 1);
  std::vector<int> source(nnz);  // original position of each permuted entry
  for (int j = 0; j < n; ++j) {
    for (int k = col_ptr[j]; k < col_ptr[j + 1]; ++k) {
      const int a = inverse[row_idx[k]], b = inverse[j];
      const int slot = next[std::max(a, b)]++;
      rows[slot] = std::min(a, b);
      source[slot] = k;
    }
  }
  std::vector<std::pair<int, int>> column;  // (row, source) of one column
  out.target.assign(nnz, 0);
  for (int c = 0; c < n; ++c) {
    column.clear();
    for (int q = p[c]; q < p[c + 1]; ++q) column.emplace_back(rows[q], source[q]);
    std::sort(column.begin(), column.end());
    for (std::size_t t = 0; t < column.size(); ++t) {
      rows[p[c] + static_cast<int>(t)] = column[t].first;
      out.target[column[t].second] = p[c] + static_cast<int>(t);
    }
  }
  return out;
}

PermutedPattern PermuteBlocks(const BlockPattern& bp, const std::vector<int>& block_perm,
                              std::span<const int> col_ptr, std::span<const int> row_idx,
                              int block) {
  // Block (R, C) of H moves to (inverse[R], inverse[C]), kept in the upper triangle (as its
  // transpose when the permutation swaps the two): the block pattern of the permuted matrix,
  // which also says which slot each of bp's blocks lands in.
  const int nb = static_cast<int>(block_perm.size());
  const std::vector<int> inverse = Inverse(block_perm);
  PermutedPattern blocks = PermuteUpper(nb, bp.col_ptr, bp.row_idx, block_perm);
  PermutedPattern out;
  out.col_ptr = std::move(blocks.col_ptr);
  out.row_idx = std::move(blocks.row_idx);
  // Where each of the caller's entries lands: block^2 doubles per block, column-major.
  std::vector<int> position(static_cast<std::size_t>(nb), -1);  // block row -> t, per column
  out.target.resize(static_cast<std::size_t>(col_ptr.back()));
  for (int cb = 0; cb < nb; ++cb) {
    for (int t = bp.col_ptr[cb]; t < bp.col_ptr[cb + 1]; ++t) position[bp.row_idx[t]] = t;
    for (int c = block * cb; c < block * (cb + 1); ++c) {
      for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
        const int r = row_idx[k], rb = r / block;
        const int rr = r % block, cc = c % block;
        const bool swapped = inverse[rb] > inverse[cb];
        out.target[k] = block * block * blocks.target[position[rb]] +
                        (swapped ? cc + block * rr : rr + block * cc);
      }
    }
  }
  return out;
}

}  // namespace slam2d::detail
