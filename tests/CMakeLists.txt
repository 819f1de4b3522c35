# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

# Where the tests find ../shared/data; the SLAM2D_SHARED_DATA environment variable overrides it.
set(SLAM2D_DEFAULT_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")

add_library(slam2d_test_common INTERFACE)
target_include_directories(slam2d_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_compile_definitions(slam2d_test_common INTERFACE
  SLAM2D_DEFAULT_SHARED_DATA="${SLAM2D_DEFAULT_SHARED_DATA}"
  SLAM2D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SLAM2D_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(slam2d_test_common INTERFACE GTest::gtest GTest::gtest_main)

# One test executable per library.
function(slam2d_add_tests name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE slam2d_test_common)
  slam2d_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir core bag eval frontend backend sim session pipeline tools regression)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND (dir IN_LIST SLAM2D_MODULES OR dir STREQUAL "regression"))
    add_subdirectory(${dir})
  endif()
endforeach()

# The installed package (tests/consumer/): `cmake --install` into a temporary prefix, an
# external CMake project and a pkg-config build against it, the Python module from it; and
# the Debian packages CPack makes.
if(SLAM2D_INSTALL AND TARGET slam2d_pipeline_shared AND TARGET slam2d)
  add_test(NAME InstallConsumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_test.sh
                                        ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  find_program(SLAM2D_DPKG_DEB dpkg-deb)
  if(SLAM2D_DPKG_DEB)
    add_test(NAME DebianPackages COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/deb_test.sh
                                         ${PROJECT_BINARY_DIR})
  endif()
  # Both install the build tree (cmake --install writes its manifest there): one at a time,
  # beside the other tests (install and cpack never build: CMAKE_SKIP_INSTALL_ALL_DEPENDENCY).
  set_tests_properties(InstallConsumer PROPERTIES TIMEOUT 600 RESOURCE_LOCK slam2d_build_tree_install)
  if(SLAM2D_DPKG_DEB)
    set_tests_properties(DebianPackages PROPERTIES TIMEOUT 600 RESOURCE_LOCK slam2d_build_tree_install)
  endif()
endif()
