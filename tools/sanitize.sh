#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# AddressSanitizer + UndefinedBehaviorSanitizer build of the test suite, then ctest.
#
#   tools/sanitize.sh [build-dir]          (default: build-sanitize next to the sources)
#
# Environment: SANITIZE_MODULES (default: every module, as the root CMakeLists.txt lists them;
# the tools' CLI tests then run the sanitized slam2d binary), SANITIZE_CXX and SANITIZE_CC
# (default clang++-14 and clang-14: they compile the suite in about two thirds of GCC's time),
# SANITIZE_OPT_FLAGS
# (default "-O1 -g1": what AddressSanitizer recommends, line tables for the stack traces,
# assertions on; it compiles in less than half the time of -O2 -g), JOBS (default nproc),
# CTEST_ARGS (extra ctest arguments, e.g. "-R Limits"), SANITIZE_CMAKE_ARGS (extra configure
# arguments, e.g. -DSLAM2D_WERROR=ON).
# Any sanitizer report aborts the test (halt_on_error), so ctest fails.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-${src}/build-sanitize}"
modules=()
[ -n "${SANITIZE_MODULES:-}" ] && modules=(-DSLAM2D_MODULES="${SANITIZE_MODULES}")
opt_flags="${SANITIZE_OPT_FLAGS:--O1 -g1}"
jobs="${JOBS:-$(nproc)}"
start=$(date +%s)
# shellcheck disable=SC2086
cmake -S "${src}" -B "${build}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER="${SANITIZE_CXX:-clang++-14}" -DCMAKE_C_COMPILER="${SANITIZE_CC:-clang-14}" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="${opt_flags}" -DCMAKE_C_FLAGS_RELWITHDEBINFO="${opt_flags}" \
  -DSLAM2D_SANITIZE=ON -DSLAM2D_BUILD_BENCH=OFF "${modules[@]}" ${SANITIZE_CMAKE_ARGS:-} >/dev/null
cmake --build "${build}" -j"${jobs}"
built=$(date +%s)
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
# shellcheck disable=SC2086
ctest --test-dir "${build}" --output-on-failure -j"${jobs}" ${CTEST_ARGS:-}
end=$(date +%s)
echo "sanitize: modules=${SANITIZE_MODULES:-all} build $((built - start)) s, tests $((end - built)) s"
