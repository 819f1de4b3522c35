# SPDX-License-Identifier: MIT
# slam2d_config: the table of the pipeline's parameters (name, member, unit, bounds, meaning)
# with the YAML reader and printer it drives, the names of the options' enums, and the table
# of the pipeline's statistics as report.json holds them.
find_package(yaml-cpp REQUIRED)
slam2d_add_library(config
  src/enum_names.cpp
  src/loop_parameters.cpp
  src/localization_parameters.cpp
  src/map_consistency_parameters.cpp
  src/parameter_value.cpp
  src/pipeline_config_yaml.cpp
  src/pipeline_parameters.cpp
  src/stats_fields.cpp
)
target_include_directories(slam2d_config_obj PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
slam2d_link(config PUBLIC slam2d_pipeline PRIVATE yaml-cpp)
