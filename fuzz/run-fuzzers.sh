#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer harnesses (clang++-14, ASan + UBSan) and runs each for a bounded time.
#
#   fuzz/run-fuzzers.sh [fuzzer...]        (default: all of them)
#
# Environment: FUZZ_SECONDS (per fuzzer, default 30), FUZZ_BUILD (build dir, default
# build-fuzz next to the sources), JOBS (build jobs and fuzzers run at once, default nproc), FUZZ_ARGS (extra libFuzzer
# flags), FUZZ_CMAKE_ARGS (extra configure arguments, e.g. -DSLAM2D_WERROR=ON). Each fuzzer starts from fuzz/corpus/<name> (read only) and keeps what it finds in
# $FUZZ_BUILD/corpus/<name>; a crash, a hang (> 10 s per input), a leak, a sanitizer report or
# an exception other than slam2d::Error fails the script and leaves the input in
# $FUZZ_BUILD/artifacts/<name>/. Turn each into a test in tests/regression/.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FUZZ_BUILD:-${src}/build-fuzz}"
seconds="${FUZZ_SECONDS:-30}"
jobs="${JOBS:-$(nproc)}"
fuzzers=("$@")
[[ ${#fuzzers[@]} -gt 0 ]] || fuzzers=(carmen g2o toro tum relations world config mcap cdr db3)

start=$(date +%s)
# shellcheck disable=SC2086
cmake -S "${src}/fuzz" -B "${build}" -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo ${FUZZ_CMAKE_ARGS:-} >/dev/null
# All of them: the whole project, whose targets build in parallel (a list of targets builds
# one after the other).
if [[ $# -eq 0 ]]; then
  cmake --build "${build}" -j"${jobs}"
else
  cmake --build "${build}" -j"${jobs}" --target "${fuzzers[@]/#/fuzz_}"
fi
echo "run-fuzzers: build $(( $(date +%s) - start )) s"

# Each fuzzer is single-threaded: run `jobs` of them at a time, then report in order.
run_one() {
  local name=$1
  local corpus="${build}/corpus/${name}" artifacts="${build}/artifacts/${name}/"
  mkdir -p "${corpus}" "${artifacts}"
  local log="${build}/fuzz_${name}.log"
  # shellcheck disable=SC2086
  if "${build}/fuzz_${name}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -print_final_stats=1 -artifact_prefix="${artifacts}" ${FUZZ_ARGS:-} \
      "${corpus}" "${src}/fuzz/corpus/${name}" >"${log}" 2>&1; then
    echo ok >"${build}/fuzz_${name}.status"
  else
    echo failed >"${build}/fuzz_${name}.status"
  fi
}
for name in "${fuzzers[@]}"; do
  rm -f "${build}/fuzz_${name}.status"
  run_one "${name}" &
  while [[ $(jobs -rp | wc -l) -ge ${jobs} ]]; do wait -n || true; done
done
wait
failed=()
for name in "${fuzzers[@]}"; do
  log="${build}/fuzz_${name}.log"
  if [[ "$(cat "${build}/fuzz_${name}.status" 2>/dev/null)" == ok ]]; then
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}")
    cov=$(grep -o 'cov: [0-9]*' "${log}" | tail -1)
    echo "run-fuzzers: ${name}: ok, ${execs:-?} executions in ${seconds} s, ${cov}"
  else
    echo "run-fuzzers: ${name}: FAILED (log ${log}, inputs in ${build}/artifacts/${name}/)"
    grep -E 'ERROR|SUMMARY|fuzz:|runtime error|Test unit written' "${log}" | head -20 || true
    failed+=("${name}")
  fi
done
echo "run-fuzzers: total $(( $(date +%s) - start )) s"
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "run-fuzzers: failed: ${failed[*]}"
  exit 1
fi
