# SPDX-License-Identifier: MIT
# slam2d_session: a run's saved session (keyframes, graph, configuration, laser geometry) and
# its file format. Depends on core and frontend only (the pipeline makes and uses sessions).
slam2d_add_library(session
  src/session.cpp
  src/session_io.cpp
)
slam2d_link(session PUBLIC slam2d_core slam2d_frontend PRIVATE ZLIB::ZLIB)
