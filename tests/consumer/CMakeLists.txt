# SPDX-License-Identifier: MIT
# A program outside slam2d's tree, built against an installed slam2d:
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX && cmake --build B
# slam2d_consumer links the shared libraries, slam2d_consumer_static the static ones.
cmake_minimum_required(VERSION 3.20)
project(slam2d_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(slam2d 0.1 CONFIG REQUIRED COMPONENTS shared static)

add_executable(slam2d_consumer consumer.cpp)
target_link_libraries(slam2d_consumer PRIVATE slam2d::pipeline)
add_executable(slam2d_consumer_static consumer.cpp)
target_link_libraries(slam2d_consumer_static PRIVATE slam2d::pipeline_static)
