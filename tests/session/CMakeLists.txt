# SPDX-License-Identifier: MIT
slam2d_add_tests(slam2d_session_tests
  test_session_io.cpp
)
target_link_libraries(slam2d_session_tests PRIVATE slam2d_session)
