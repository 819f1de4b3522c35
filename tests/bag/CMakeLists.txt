# SPDX-License-Identifier: MIT
# The bag reader against bags written by independent implementations: Debian's python3-rosbag
# (ROS 1), @mcap/core with @foxglove/rosmsg2-serialization (MCAP, npm), and Python's sqlite3 with
# those CDR payloads (rosbag2 .db3). The fixture scripts run at test time with Debian's python3, where python3-rosbag lives.
find_program(SLAM2D_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SLAM2D_DEBIAN_PYTHON)
  set(SLAM2D_DEBIAN_PYTHON /usr/bin/python3)
endif()
# The MCAP fixture's npm packages are installed at test time into the build tree.
set(SLAM2D_MCAP_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/mcap_fixture)
configure_file(mcap_fixture/package.json ${SLAM2D_MCAP_FIXTURE_DIR}/package.json COPYONLY)
slam2d_add_tests(slam2d_bag_tests
  test_cdr.cpp
  test_db3.cpp
  test_float_angle.cpp
  test_mcap.cpp
  test_ros1_bag.cpp
  test_convert_units.cpp
)
# The command-line tests run the slam2d command (tools/), when it is built.
if(TARGET slam2d)
  target_sources(slam2d_bag_tests PRIVATE test_bag_cli.cpp test_convert.cpp test_convert_errors.cpp)
  target_compile_definitions(slam2d_bag_tests PRIVATE SLAM2D_EXE="$<TARGET_FILE:slam2d>")
  add_dependencies(slam2d_bag_tests slam2d)
endif()
target_include_directories(slam2d_bag_tests PRIVATE ${PROJECT_SOURCE_DIR}/bag/src)
find_package(nlohmann_json REQUIRED)
target_link_libraries(slam2d_bag_tests PRIVATE slam2d_bag slam2d_bag_core nlohmann_json::nlohmann_json)
target_compile_definitions(slam2d_bag_tests PRIVATE
  SLAM2D_DEBIAN_PYTHON="${SLAM2D_DEBIAN_PYTHON}"
  SLAM2D_BAG_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}"
  SLAM2D_MCAP_FIXTURE_DIR="${SLAM2D_MCAP_FIXTURE_DIR}")
