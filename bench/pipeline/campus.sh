#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The large-loop check: simulates bench/pipeline/campus_world.txt (a 250 m x 150 m corridor
# loop driven twice, 3,213 s, 32,128 scans; make_loop_world.py says what it is), runs
# `slam2d run` on it and scores the result against the exact ground truth: relations, ATE and
# loop-closure precision/recall. Not shipped in data/ (7 MB): the simulator makes it again,
# byte-identical for a seed.
# Usage: bench/pipeline/campus.sh [SLAM2D_BINARY] [OUTDIR] [CONFIG_YAML]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
slam2d="${1:-$root/build/tools/slam2d}"
out="${2:-$root/out/campus}"
config="${3:-}"
mkdir -p "$out"
[ -f "$out/sim/log.clf.gz" ] ||
  "$slam2d" simulate --world "$root/bench/pipeline/campus_world.txt" -o "$out/sim" > /dev/null
args=()
[ -n "$config" ] && args+=(--config "$config")
"$slam2d" run "$out/sim/log.clf.gz" -o "$out/run" --no-map "${args[@]}" > /dev/null
"$slam2d" eval "$out/run" --relations "$out/sim/relations" --gt "$out/sim/groundtruth.tum" --json \
  > "$out/run/eval.json"
python3 "$root/bench/pipeline/tables.py" campus "$out/run"
