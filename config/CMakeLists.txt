# SPDX-License-Identifier: MIT
# slam2d_config: the table of the pipeline's parameters (name, member, unit, bounds, meaning)
# with the YAML reader and printer it drives, the names of the options' enums, and the table
# of the pipeline's statistics as report.json holds them.
find_package(yaml-cpp REQUIRED)
add_library(slam2d_config STATIC
  src/enum_names.cpp
  src/loop_parameters.cpp
  src/map_consistency_parameters.cpp
  src/parameter_value.cpp
  src/pipeline_config_yaml.cpp
  src/pipeline_parameters.cpp
  src/stats_fields.cpp
)
add_library(slam2d::config ALIAS slam2d_config)
target_include_directories(slam2d_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slam2d_config PUBLIC slam2d_pipeline PRIVATE yaml-cpp)
slam2d_warnings(slam2d_config)
