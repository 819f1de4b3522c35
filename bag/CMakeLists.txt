# SPDX-License-Identifier: MIT
# slam2d_bag: one reader for every laser log (CARMEN and ROS bags).
#   slam2d_bag_core  the scan assembler (tf tree, odometry interpolation), the MCAP record reader
#                    and the CDR decoders, the MCAP and CDR writers, the rosbag2 SQLite reader
#                    (zstd, lz4, zlib, sqlite3, yaml-cpp private); what fuzz/ builds
#   slam2d_bag_ros1  ROS 1 bags through rosbag_storage, whose headers stay in its one .cpp,
#                    compiled as C++17 because ROS 1's generated headers do not compile as C++20
#   slam2d_bag       LogReader, SummarizeBag and ConvertLog over all of them
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
find_package(yaml-cpp REQUIRED)

slam2d_add_library(bag_core INTERNAL
  src/bag_scan_reader.cpp
  src/cdr.cpp
  src/cdr_writer.cpp
  src/db3_source.cpp
  src/float_angle.cpp
  src/mcap_bag_writer.cpp
  src/mcap_reader.cpp
  src/mcap_source.cpp
  src/mcap_writer.cpp
  src/rosbag2_folder.cpp
  src/tf_tree.cpp
)
slam2d_link(bag_core PUBLIC slam2d_core PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 PkgConfig::SQLITE3 ZLIB::ZLIB yaml-cpp)

option(SLAM2D_BAG_WITHOUT_ROS1 "Build only slam2d_bag_core (no rosbag_storage), as fuzz/ does" OFF)
if(SLAM2D_BAG_WITHOUT_ROS1)
  return()
endif()

find_package(RosbagStorage REQUIRED)
slam2d_add_library(bag_ros1 INTERNAL NO_INCLUDE src/ros1_bag_source.cpp src/ros1_bag_writer.cpp)
set_target_properties(slam2d_bag_ros1_obj PROPERTIES CXX_STANDARD 17)
slam2d_link(bag_ros1 PRIVATE Rosbag::storage slam2d_core)

slam2d_add_library(bag
  src/bag_sink.cpp
  src/bag_summary.cpp
  src/carmen_sink.cpp
  src/log_convert.cpp
  src/log_reader.cpp
)
slam2d_link(bag PUBLIC slam2d_core PRIVATE slam2d_bag_core slam2d_bag_ros1 ZLIB::ZLIB)
