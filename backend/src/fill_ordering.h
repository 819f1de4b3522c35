// SPDX-License-Identifier: MIT
// Private: SparseCholesky's fill-reducing orderings of the block graph, what each costs, and
// the automatic choice between them.
#pragma once

#include <vector>

#include "permuted_pattern.h"
#include "slam2d/backend/sparse_cholesky.h"

namespace slam2d::detail {

/// AMD on the block graph: permuted block k is original block result[k]; with
/// `multiply_subtracts`, AMD's count of an LDL^T factorisation's multiply-subtract pairs for
/// the block graph as a scalar matrix. Throws Error when AMD fails.
std::vector<int> BlockAmd(const BlockPattern& bp, double* multiply_subtracts = nullptr);

/// METIS nested dissection (METIS_NodeND, through CHOLMOD) of the block graph, postordered.
/// Throws Error when METIS fails.
std::vector<int> BlockNestedDissection(const BlockPattern& bp);

/// Whether `perm` holds each of 0 .. n - 1 once.
bool IsPermutation(const std::vector<int>& perm, int n);

/// The scalar multiply-adds of factorising under `perm` (sparse_cholesky.h's factor_flops()
/// for `block` x `block` blocks), from the elimination tree's column counts.
double BlockOrderingFlops(const BlockPattern& bp, const std::vector<int>& perm, int block);

/// The ordering `requested`, or for kAuto the cheaper of AMD and nested dissection (the
/// latter tried only from kNestedDissectionMinFlops), by factorisation flops.
BlockOrdering ChooseBlockOrdering(const BlockPattern& bp, FillOrdering requested, int block);

}  // namespace slam2d::detail
