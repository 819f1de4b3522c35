# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_backend_tests
  test_se2_error.cpp
  test_normal_equations.cpp
  test_optimizer.cpp
  test_incremental_optimizer.cpp
  test_robust_kernel.cpp
  test_posegraph_datasets.cpp
  test_pcg.cpp
  test_block_cholesky.cpp
  test_lago.cpp
  test_initial_guess.cpp
  test_solver_comparison.cpp
  # The generated Manhattan worlds of the large-graph benchmark (bench/backend/).
  ${PROJECT_SOURCE_DIR}/bench/backend/manhattan_world.cpp
)
target_link_libraries(slam2d_backend_tests PRIVATE slam2d_backend slam2d_core)
