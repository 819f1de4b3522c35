# SPDX-License-Identifier: MIT
# slam2d_bag: one reader for every laser log (CARMEN and ROS bags). rosbag_storage and the ROS 1
# message headers are private to src/ros1_bag_source.cpp, compiled as C++17 in its own
# library because ROS 1's generated headers do not compile as C++20.
find_package(RosbagStorage REQUIRED)

add_library(slam2d_bag_ros1 STATIC src/ros1_bag_source.cpp)
set_target_properties(slam2d_bag_ros1 PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)
target_link_libraries(slam2d_bag_ros1 PRIVATE Rosbag::storage slam2d_core)
slam2d_warnings(slam2d_bag_ros1)

add_library(slam2d_bag STATIC
  src/bag_scan_reader.cpp
  src/bag_summary.cpp
  src/float_angle.cpp
  src/log_reader.cpp
  src/tf_tree.cpp
)
add_library(slam2d::bag ALIAS slam2d_bag)
target_include_directories(slam2d_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slam2d_bag PUBLIC slam2d_core PRIVATE slam2d_bag_ros1)
slam2d_warnings(slam2d_bag)
