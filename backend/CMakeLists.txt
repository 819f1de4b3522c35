# SPDX-License-Identifier: MIT
# slam2d_backend: sparse SE(2) pose-graph optimisation (Gauss-Newton / Levenberg-Marquardt on
# CHOLMOD). CHOLMOD stays inside sparse_cholesky.cpp; links slam2d_core only.
find_package(CHOLMOD REQUIRED)
slam2d_add_library(backend
  src/block_cholesky.cpp
  src/factor_method.cpp
  src/graph_check.cpp
  src/incremental_optimizer.cpp
  src/initial_guess.cpp
  src/lago.cpp
  src/normal_equations.cpp
  src/optimizer.cpp
  src/optimizer_core.cpp
  src/optimizer_marginals.cpp
  src/pcg.cpp
  src/fill_ordering.cpp
  src/permuted_pattern.cpp
  src/robust_kernel.cpp
  src/spanning_tree.cpp
  src/sparse_cholesky.cpp
)
get_target_property(_cholmod_inc CHOLMOD::CHOLMOD INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(slam2d_backend_obj SYSTEM PRIVATE ${_cholmod_inc})
slam2d_link(backend PUBLIC slam2d_core PRIVATE CHOLMOD::CHOLMOD)
