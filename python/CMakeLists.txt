# SPDX-License-Identifier: MIT
# The Python module `slam2d`: the package python/slam2d/ (pure Python) around the compiled
# slam2d._slam2d (pybind11), which links the static libraries (position-independent), so it
# needs no libslam2d_*.so at run time. pybind11's headers stay in python/src.
#
# The interpreter is Debian's /usr/bin/python3 when present (the one python3-pybind11 and
# python3-numpy are installed for), whatever python3 comes first on PATH; override with
# -DPython3_EXECUTABLE=... . In the build tree the package is laid out in build/python/, so
# PYTHONPATH=build/python imports it; `cmake --install` puts it in
# PREFIX/${SLAM2D_PYTHON_INSTALL_DIR} (Debian's folder for /usr; for another prefix add that
# folder to PYTHONPATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "slam2d: no Python module (needs python3-dev and python3-pybind11; "
                 "tools/install-deps.sh installs them)")
  return()
endif()

set(SLAM2D_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where `cmake --install` puts the Python package slam2d, relative to the prefix")

pybind11_add_module(slam2d_python MODULE NO_EXTRAS src/bind_log.cpp src/bind_pipeline.cpp src/bind_eval.cpp)
set_target_properties(slam2d_python PROPERTIES OUTPUT_NAME _slam2d
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/slam2d)
target_link_libraries(slam2d_python PRIVATE slam2d_bag slam2d_config slam2d_eval slam2d_pipeline)
slam2d_warnings(slam2d_python)

# The pure-Python part beside the compiled one, in the build tree and in the install.
set(_py_sources slam2d/__init__.py)
foreach(f ${_py_sources})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()
install(TARGETS slam2d_python LIBRARY DESTINATION ${SLAM2D_PYTHON_INSTALL_DIR}/slam2d COMPONENT python)
install(FILES ${_py_sources} DESTINATION ${SLAM2D_PYTHON_INSTALL_DIR}/slam2d COMPONENT python)
set(SLAM2D_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "")

if(SLAM2D_BUILD_TESTS AND TARGET slam2d)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    message(STATUS "slam2d: Python tests not registered (needs python3-pytest, python3-numpy)")
  else()
    add_test(NAME PythonModule
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(PythonModule PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};SLAM2D_BIN=$<TARGET_FILE:slam2d>;SLAM2D_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
    add_test(NAME PythonOfficeExample
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/office.py
                     ${PROJECT_SOURCE_DIR}/data/office ${CMAKE_CURRENT_BINARY_DIR}/office-example)
    set_tests_properties(PythonOfficeExample PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endif()
