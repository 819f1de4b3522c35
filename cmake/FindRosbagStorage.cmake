# SPDX-License-Identifier: MIT
# Debian's ROS 1 rosbag_storage (librosbag-storage-dev) and the runtime libraries its headers
# need, as the imported target Rosbag::storage. Its pkg-config file names a pluginlib.pc that
# Debian does not ship, and its headers include pluginlib and class_loader from their own
# include folders (with ROS 2's rcutils, rcpputils and ament_index_cpp), so they are found here
# by hand.
find_path(ROSBAG_STORAGE_INCLUDE_DIR rosbag/bag.h)
find_path(ROSBAG_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(ROSBAG_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(ROSBAG_RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
find_path(ROSBAG_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(ROSBAG_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
set(_rosbag_libs rosbag_storage roscpp_serialization rostime cpp_common console_bridge boost_filesystem)
set(ROSBAG_STORAGE_LIBRARIES)
foreach(lib ${_rosbag_libs})
  find_library(ROSBAG_LIB_${lib} ${lib})
  list(APPEND ROSBAG_STORAGE_LIBRARIES ${ROSBAG_LIB_${lib}})
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(RosbagStorage DEFAULT_MSG
  ROSBAG_STORAGE_INCLUDE_DIR ROSBAG_PLUGINLIB_INCLUDE_DIR ROSBAG_CLASS_LOADER_INCLUDE_DIR
  ROSBAG_RCUTILS_INCLUDE_DIR ROSBAG_RCPPUTILS_INCLUDE_DIR ROSBAG_AMENT_INDEX_INCLUDE_DIR
  ROSBAG_LIB_rosbag_storage ROSBAG_LIB_roscpp_serialization ROSBAG_LIB_rostime
  ROSBAG_LIB_cpp_common ROSBAG_LIB_console_bridge ROSBAG_LIB_boost_filesystem)
if(RosbagStorage_FOUND AND NOT TARGET Rosbag::storage)
  add_library(Rosbag::storage INTERFACE IMPORTED)
  set_target_properties(Rosbag::storage PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES
      "${ROSBAG_STORAGE_INCLUDE_DIR};${ROSBAG_PLUGINLIB_INCLUDE_DIR};${ROSBAG_CLASS_LOADER_INCLUDE_DIR};${ROSBAG_RCUTILS_INCLUDE_DIR};${ROSBAG_RCPPUTILS_INCLUDE_DIR};${ROSBAG_AMENT_INDEX_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${ROSBAG_STORAGE_LIBRARIES}")
endif()
