# SPDX-License-Identifier: MIT
# slam2d_sim: worlds, ray casting, robot motion, lidar and odometry noise, dataset output.
slam2d_add_library(sim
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
slam2d_link(sim PUBLIC slam2d_core PRIVATE ZLIB::ZLIB)
