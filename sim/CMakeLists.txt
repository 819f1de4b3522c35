# SPDX-License-Identifier: MIT
# slam2d_sim: worlds, ray casting, robot motion, lidar and odometry noise, dataset output.
add_library(slam2d_sim STATIC
  src/builtin_worlds.cpp
  src/gzip.cpp
  src/lidar.cpp
  src/motion.cpp
  src/odometry_model.cpp
  src/random.cpp
  src/ray_caster.cpp
  src/relations_sampler.cpp
  src/simulator.cpp
  src/world.cpp
  src/world_io.cpp
  src/world_raster.cpp
)
add_library(slam2d::sim ALIAS slam2d_sim)
target_include_directories(slam2d_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slam2d_sim PUBLIC slam2d_core PRIVATE ZLIB::ZLIB)
slam2d_warnings(slam2d_sim)
