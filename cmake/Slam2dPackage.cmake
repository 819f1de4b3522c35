# SPDX-License-Identifier: MIT
# What `cmake --install` puts in the prefix, in two components:
#   runtime  the slam2d command, the shared libraries, the Python module, LICENSE
#   dev      the headers, the static libraries, the CMake package (find_package(slam2d)) and
#            slam2d.pc
# and the Debian packages CPack makes of them (cmake/Slam2dCPack.cmake).
include(CMakePackageConfigHelpers)
set(SLAM2D_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/slam2d)

if(TARGET slam2d)
  install(TARGETS slam2d RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

if(TARGET slam2d_core_shared)
  install(EXPORT slam2d-shared-targets NAMESPACE slam2d:: DESTINATION ${SLAM2D_CMAKE_DIR}
          COMPONENT dev)
endif()
install(EXPORT slam2d-static-targets NAMESPACE slam2d:: DESTINATION ${SLAM2D_CMAKE_DIR}
        COMPONENT dev)

set(SLAM2D_HAS_ROS1 OFF)
if(TARGET slam2d_bag_ros1)
  set(SLAM2D_HAS_ROS1 ON)
endif()
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/slam2dConfig.cmake.in
  ${PROJECT_BINARY_DIR}/slam2dConfig.cmake INSTALL_DESTINATION ${SLAM2D_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/slam2dConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/slam2dConfig.cmake ${PROJECT_BINARY_DIR}/slam2dConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/FindCHOLMOD.cmake
              ${CMAKE_CURRENT_LIST_DIR}/FindRosbagStorage.cmake
        DESTINATION ${SLAM2D_CMAKE_DIR} COMPONENT dev)

# pkg-config: the libraries in link order (users first); the static ones' own dependencies in
# Requires.private / Libs.private for `pkg-config --static`.
set(SLAM2D_PC_LIBS "")
foreach(name config pipeline session backend frontend bag eval sim core)
  if(TARGET slam2d_${name})
    string(APPEND SLAM2D_PC_LIBS " -lslam2d_${name}")
  endif()
endforeach()
string(STRIP "${SLAM2D_PC_LIBS}" SLAM2D_PC_LIBS)
set(SLAM2D_PC_REQUIRES_PRIVATE "yaml-cpp libpng zlib libzstd liblz4 sqlite3 cairo fontconfig")
set(SLAM2D_PC_LIBS_PRIVATE "-lslam2d_bag_core")
if(SLAM2D_HAS_ROS1)
  string(APPEND SLAM2D_PC_LIBS_PRIVATE " -lslam2d_bag_ros1 -lrosbag_storage -lroscpp_serialization"
         " -lrostime -lcpp_common -lconsole_bridge -lboost_filesystem")
endif()
string(APPEND SLAM2D_PC_LIBS_PRIVATE " -lcholmod -lamd -lcolamd -lcamd -lccolamd -lsuitesparseconfig")
# Relocatable: the prefix is found from the .pc file's own folder (`cmake --install --prefix`,
# the .deb's /usr).
file(RELATIVE_PATH SLAM2D_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${CMAKE_CURRENT_LIST_DIR}/slam2d.pc.in ${PROJECT_BINARY_DIR}/slam2d.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/slam2d.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT dev)

include(Slam2dCPack)
