// SPDX-License-Identifier: MIT
// Private: the fill-reducing ordering of SparseCholesky and the pattern of the permuted
// matrix, computed once per pattern so that each factorisation only scatters new values.
#pragma once

#include <span>
#include <vector>

namespace slam2d::detail {

/// The pattern of `block` x `block` blocks of an upper-triangle pattern: a block is in it when
/// any of its entries is, the diagonal block always; rows sorted within each block column.
struct BlockPattern {
  std::vector<int> col_ptr, row_idx;
};

/// The block pattern of the n x n upper-triangle pattern (col_ptr, row_idx); `block` divides n.
BlockPattern BlockPatternOf(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                            int block);

/// The scalar permutation of a block permutation: permuted unknown k is original unknown
/// result[k], each block's unknowns kept together and in order.
std::vector<int> ExpandBlockPermutation(const std::vector<int>& block_perm, int block);

/// The upper triangle of a permuted matrix P H P^T: its compressed columns (rows sorted within
/// each) and where each of H's entries goes (entry k of H is entry target[k] of P H P^T).
struct PermutedPattern {
  std::vector<int> col_ptr, row_idx, target;
};

/// Entry (i, j) of H's upper triangle moves to (inverse[i], inverse[j]) with perm[inverse[i]]
/// = i, kept in the upper triangle.
PermutedPattern PermuteUpper(int n, std::span<const int> col_ptr, std::span<const int> row_idx,
                             const std::vector<int>& perm);

/// The same for `block` x `block` blocks: the permuted block pattern of `bp` under
/// `block_perm`, and where each of H's scalar entries goes in an array of block^2 doubles per
/// block, column-major (a block that the permutation moves below the diagonal is stored
/// transposed).
PermutedPattern PermuteBlocks(const BlockPattern& bp, const std::vector<int>& block_perm,
                              std::span<const int> col_ptr, std::span<const int> row_idx,
                              int block);

}  // namespace slam2d::detail
