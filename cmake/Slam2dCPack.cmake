# SPDX-License-Identifier: MIT
# Debian packages of the install components (`cpack -G DEB` in the build folder):
#   slam2d_VERSION_amd64.deb          runtime: the slam2d command and the shared libraries
#   slam2d-dev_VERSION_amd64.deb      headers, static libraries, CMake package, slam2d.pc
#   python3-slam2d_VERSION_amd64.deb  the Python module (when it is built)
# The runtime packages' Depends come from dpkg-shlibdeps on their binaries; the -dev package
# names the -dev packages of the public headers (Eigen) and, as Recommends, those the static
# libraries need at link time.
set(CPACK_PACKAGE_NAME slam2d)
set(CPACK_PACKAGE_VENDOR "slam2d contributors")
set(CPACK_PACKAGE_CONTACT "slam2d contributors <slam2d@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Graph-based 2-D lidar SLAM")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
set(CPACK_GENERATOR DEB)
set(CPACK_COMPONENTS_ALL runtime dev)
if(TARGET slam2d_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
endif()

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME slam2d)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# The plots' font (`slam2d eval --plot`): fontconfig falls back to another without it.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "fonts-dejavu-core")
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION
  "Graph-based 2-D lidar SLAM: the slam2d command and shared libraries\n\
slam2d tracks laser scans by ICP, closes loops with a correlative matcher, optimises the\n\
pose graph and writes the trajectory, the graph and an occupancy-grid map.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME slam2d-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "slam2d (= ${PROJECT_VERSION}), libeigen3-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS
  "zlib1g-dev, libpng-dev, libyaml-cpp-dev, libsuitesparse-dev, libnanoflann-dev, libzstd-dev, liblz4-dev, libsqlite3-dev, libcairo2-dev, libfontconfig-dev, librosbag-storage-dev, pkg-config")
set(CPACK_DEBIAN_DEV_DESCRIPTION
  "Graph-based 2-D lidar SLAM: headers, static libraries, CMake package\n\
find_package(slam2d CONFIG) gives slam2d::core, ::frontend, ::backend, ::pipeline and the\n\
other libraries (shared; COMPONENTS static adds slam2d::*_static); slam2d.pc for pkg-config.")

set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-slam2d)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS "python3 (>= 3.11), python3 (<< 3.12), python3-numpy")
set(CPACK_DEBIAN_PYTHON_DESCRIPTION
  "Graph-based 2-D lidar SLAM: Python module\n\
import slam2d: read laser logs, run the SLAM pipeline, get the trajectory and the map as\n\
NumPy arrays, and score trajectories (relations metric, ATE, RPE).")
include(CPack)
