# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_tools_tests
  test_cli.cpp
  test_cli_options.cpp
  test_cli_plot.cpp
  test_cli_localize.cpp
  test_cli_reuse.cpp
  test_config_yaml.cpp
  test_parameter_table.cpp
)
target_include_directories(slam2d_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools)
find_package(tinyxml2 REQUIRED)  # the plot tests parse the SVG figures
target_link_libraries(slam2d_tools_tests PRIVATE slam2d_config slam2d_eval tinyxml2::tinyxml2 ZLIB::ZLIB)
target_compile_definitions(slam2d_tools_tests PRIVATE SLAM2D_EXE="$<TARGET_FILE:slam2d>")
add_dependencies(slam2d_tools_tests slam2d)
