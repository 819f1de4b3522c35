# SPDX-License-Identifier: MIT
# libFuzzer harnesses for every slam2d reader. A separate CMake project (the main build uses
# GCC; libFuzzer needs clang) that builds only slam2d_core, slam2d_sim, slam2d_config (the
# YAML config reader) and slam2d_bag_core (MCAP, CDR, .db3; not the ROS 1 reader), instrumented with -fsanitize=fuzzer-no-link,address,undefined:
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14
#   cmake --build build-fuzz -j2
#
# or simply fuzz/run-fuzzers.sh, which also runs them.
cmake_minimum_required(VERSION 3.20)
project(slam2d_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
option(SLAM2D_WERROR "Treat warnings as errors on slam2d's own targets" OFF)

get_filename_component(SLAM2D_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
list(APPEND CMAKE_MODULE_PATH "${SLAM2D_ROOT}/cmake")
include(Slam2dWarnings)
include(Slam2dLibrary)

# Everything (the libraries too) gets coverage feedback and the sanitizers; UB aborts.
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(yaml-cpp REQUIRED)
add_subdirectory(${SLAM2D_ROOT}/core core)
add_subdirectory(${SLAM2D_ROOT}/sim sim)
set(SLAM2D_BAG_WITHOUT_ROS1 ON CACHE BOOL "" FORCE)
add_subdirectory(${SLAM2D_ROOT}/bag bag)

# The config library (config/) links slam2d_pipeline for the option structs' headers; behind
# them it calls only the back end's robust-kernel and factorisation names. Here a stand-in for
# the pipeline gives it those headers and those two files (the front end and the back end
# proper would need nanoflann, PCL and CHOLMOD).
add_library(slam2d_fuzz_pipeline_headers STATIC
  ${SLAM2D_ROOT}/backend/src/robust_kernel.cpp
  ${SLAM2D_ROOT}/backend/src/factor_method.cpp)
target_include_directories(slam2d_fuzz_pipeline_headers PUBLIC
  ${SLAM2D_ROOT}/pipeline/include ${SLAM2D_ROOT}/backend/include ${SLAM2D_ROOT}/frontend/include)
target_link_libraries(slam2d_fuzz_pipeline_headers PUBLIC slam2d_core)
add_library(slam2d_pipeline ALIAS slam2d_fuzz_pipeline_headers)
add_subdirectory(${SLAM2D_ROOT}/config config)

set(SLAM2D_FUZZERS carmen g2o toro tum relations world config mcap cdr db3)
foreach(name ${SLAM2D_FUZZERS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE slam2d_core)
  slam2d_warnings(fuzz_${name})
endforeach()
target_link_libraries(fuzz_world PRIVATE slam2d_sim)
target_link_libraries(fuzz_config PRIVATE slam2d_config)
foreach(name mcap cdr db3)
  target_link_libraries(fuzz_${name} PRIVATE slam2d_bag_core)
  target_include_directories(fuzz_${name} PRIVATE ${SLAM2D_ROOT}/bag/src)
endforeach()
