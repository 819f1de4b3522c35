# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's PCL config pulls VTK, which pulls MPI::MPI_C.
project(slam2d VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SLAM2D_WERROR "Treat warnings as errors on slam2d's own targets" OFF)
option(SLAM2D_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SLAM2D_BUILD_BENCH "Build the benchmarks (needs Google Benchmark, Ceres)" ON)
option(SLAM2D_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# Each library's sources are compiled once (position-independent) into an object library that
# makes both its static library and, with this option, its shared one. The sanitizer build
# has no use for the shared libraries nor for the Python module (which would need the
# sanitizer runtime preloaded into python3).
if(SLAM2D_SANITIZE)
  set(_slam2d_default_on OFF)
else()
  set(_slam2d_default_on ON)
endif()
option(SLAM2D_SHARED_LIBS "Also build the shared libraries (libslam2d_*.so)" ${_slam2d_default_on})
option(SLAM2D_BUILD_PYTHON "Build the Python module slam2d (python/; pybind11, NumPy)"
       ${_slam2d_default_on})
option(SLAM2D_INSTALL "Install rules, CMake package, pkg-config file and CPack packages" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(Slam2dWarnings)
include(Slam2dLibrary)

if(SLAM2D_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SLAM2D_BUILD_TESTS)
  enable_testing()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)

# Every library by default; a developer may build a subset, e.g. -DSLAM2D_MODULES="core;bag;eval;tools".
set(SLAM2D_MODULES core bag eval frontend backend sim session pipeline config tools CACHE STRING "Folders to build")
foreach(module ${SLAM2D_MODULES})
  add_subdirectory(${module})
endforeach()

if(SLAM2D_BUILD_PYTHON AND "pipeline" IN_LIST SLAM2D_MODULES AND "config" IN_LIST SLAM2D_MODULES
   AND "bag" IN_LIST SLAM2D_MODULES AND "eval" IN_LIST SLAM2D_MODULES)
  add_subdirectory(python)
endif()
if(SLAM2D_INSTALL)
  # `cmake --install` and cpack install what is built; they never build (a test packages the
  # build tree while other tests run its programs).
  set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
  include(Slam2dPackage)
endif()

if(SLAM2D_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SLAM2D_BUILD_BENCH)
  add_subdirectory(bench)
endif()
