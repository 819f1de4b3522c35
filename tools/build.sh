#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Configures and builds slam2d in Release into ${SLAM2D_BUILD_DIR:-build}. Extra arguments go to
# CMake's configure step (e.g. -DSLAM2D_WERROR=ON).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${SLAM2D_BUILD_DIR:-$root/build}"
jobs="${SLAM2D_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$build" -j "$jobs"
