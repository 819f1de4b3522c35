# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_sim_tests
  test_noise.cpp
  test_ray_caster.cpp
  test_shipped_data.cpp
  test_simulation.cpp
  test_world.cpp
)
target_link_libraries(slam2d_sim_tests PRIVATE slam2d_sim slam2d_core)
