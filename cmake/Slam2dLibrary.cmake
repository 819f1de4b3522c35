# SPDX-License-Identifier: MIT
# slam2d's libraries, each compiled once and packaged twice.
#
#   slam2d_add_library(NAME SOURCES...)
#     slam2d_NAME_obj  OBJECT library: the sources, compiled once, position-independent
#     slam2d_NAME      STATIC library of those objects (what the build tree's tests, tools and
#                      benchmarks link; installed as slam2d::NAME_static)
#     slam2d_NAME_shared  SHARED library of the same objects, when SLAM2D_SHARED_LIBS is on
#                      (installed as slam2d::NAME); libslam2d_NAME.so.MAJOR.MINOR
#   Options: INTERNAL  a static-only helper library of another (not a target of its own for
#                      users; installed only for the static libraries that link it)
#            NO_INCLUDE  no public include/ folder of its own
#
#   slam2d_link(NAME PUBLIC deps... PRIVATE deps...)
#     target_link_libraries for the three: slam2d_* dependencies are mapped to the static or
#     shared variant; anything else (third-party targets) is linked as it is. Private
#     dependencies stay out of the shared library's interface; the static one needs them at
#     link time, so its exported interface names them ($<LINK_ONLY:...>).
include_guard(GLOBAL)

function(slam2d_add_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "INTERNAL;NO_INCLUDE" "" "")
  set(lib slam2d_${name})
  add_library(${lib}_obj OBJECT ${arg_UNPARSED_ARGUMENTS})
  set_target_properties(${lib}_obj PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Calls inside one library need not go through the PLT: the shared libraries are not meant
  # to have their functions interposed, and the code stays what the static build had.
  target_compile_options(${lib}_obj PRIVATE -fno-semantic-interposition)
  slam2d_warnings(${lib}_obj)
  set(variants ${lib})
  add_library(${lib} STATIC $<TARGET_OBJECTS:${lib}_obj>)
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name}_static)
  add_library(slam2d::${name}_static ALIAS ${lib})
  if(SLAM2D_SHARED_LIBS AND NOT arg_INTERNAL)
    add_library(${lib}_shared SHARED $<TARGET_OBJECTS:${lib}_obj>)
    set_target_properties(${lib}_shared PROPERTIES
      OUTPUT_NAME ${lib} EXPORT_NAME ${name}
      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
      INSTALL_RPATH "$ORIGIN")
    add_library(slam2d::${name} ALIAS ${lib}_shared)
    list(APPEND variants ${lib}_shared)
  elseif(NOT arg_INTERNAL)
    add_library(slam2d::${name} ALIAS ${lib})
  endif()
  if(NOT arg_NO_INCLUDE)
    foreach(t ${lib}_obj ${variants})
      target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    endforeach()
    if(SLAM2D_INSTALL AND NOT arg_INTERNAL)
      install(DIRECTORY include/slam2d DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
    endif()
  endif()
  if(SLAM2D_INSTALL)
    install(TARGETS ${lib} EXPORT slam2d-static-targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
    if(TARGET ${lib}_shared)
      install(TARGETS ${lib}_shared EXPORT slam2d-shared-targets
              LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
                      NAMELINK_COMPONENT dev)
    endif()
  endif()
endfunction()

# The variant of dependency `dep` that goes with `target` (slam2d_X, slam2d_X_shared, or the
# object library, which takes the static one's usage requirements).
function(_slam2d_variant_of out dep target)
  set(result ${dep})
  if(target MATCHES "_shared$" AND dep MATCHES "^slam2d_" AND TARGET ${dep}_shared)
    set(result ${dep}_shared)
  endif()
  set(${out} ${result} PARENT_SCOPE)
endfunction()

function(slam2d_link name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "PUBLIC;PRIVATE")
  set(lib slam2d_${name})
  foreach(t ${lib}_obj ${lib} ${lib}_shared)
    if(NOT TARGET ${t})
      continue()
    endif()
    foreach(scope PUBLIC PRIVATE)
      foreach(dep ${arg_${scope}})
        _slam2d_variant_of(mapped ${dep} ${t})
        target_link_libraries(${t} ${scope} ${mapped})
      endforeach()
    endforeach()
  endforeach()
endfunction()
