#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command on a fresh Debian 12 machine: install the packages, build in Release, run the tests.
# Tests on ../shared/data skip where it is absent; SLAM2D_REQUIRE_SHARED_DATA=1 makes that fail.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/install-deps.sh"
"$root/tools/build.sh" "$@"
build="${SLAM2D_BUILD_DIR:-$root/build}"
cd "$build"
ctest --output-on-failure -j "${SLAM2D_JOBS:-$(nproc)}"
