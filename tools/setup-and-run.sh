#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One command on a fresh Debian 12 machine: install the packages, build in Release, then run
# slam2d's main job on the project's default data and say where the outputs are.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/tools/install-deps.sh"
"$root/tools/build.sh"
build="${SLAM2D_BUILD_DIR:-$root/build}"
out="${SLAM2D_OUT:-$root/out}"
mkdir -p "$out"
"$root/tools/main-job.sh" "$build/tools/slam2d" "$out"
