#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One configuration over many simulated worlds: simulates WORLD with seeds FIRST..LAST (each a
# new log: other noise, other odometry drift, other people), runs `slam2d run` on each and
# scores it against the exact ground truth. The shipped datasets are one seed each, and a
# parameter that helps one seed of a world may only be luck; `paired.py` compares two runs of
# this script seed by seed (the mean difference and its standard error).
# Usage: bench/pipeline/seeds.sh SLAM2D_BINARY OUTDIR CONFIG_YAML WORLD RATE FIRST LAST [SIMULATE_ARGS...]
#   CONFIG_YAML: the `slam2d run --config` file ("" for the defaults).
#   WORLD, RATE: `slam2d simulate --world WORLD --rate RATE` (the shipped worlds: office 10,
#   corridor 10, building 5); SIMULATE_ARGS: more simulate options (e.g. --odom-trans-scale 1.0).
# Writes OUTDIR/SEED/WORLD/eval.json (and the run's outputs), the simulated logs in OUTDIR/sim.
set -euo pipefail
[ $# -ge 7 ] || { sed -n '3,13p' "$0"; exit 2; }
slam2d=$1 out=$2 config=$3 world=$4 rate=$5 first=$6 last=$7
shift 7
mkdir -p "$out/sim"
args=()
[ -n "$config" ] && args+=(--config "$config")
for seed in $(seq "$first" "$last"); do
  sim="$out/sim/${world}_$seed"
  [ -f "$sim/log.clf.gz" ] ||
    "$slam2d" simulate --world "$world" --seed "$seed" --rate "$rate" "$@" -o "$sim" > /dev/null
  dir="$out/$seed/$world"
  "$slam2d" run "$sim/log.clf.gz" -o "$dir" --no-map "${args[@]}" > /dev/null
  "$slam2d" eval "$dir" --relations "$sim/relations" --gt "$sim/groundtruth.tum" --json \
    > "$dir/eval.json"
done
echo "$world seeds $first-$last: $out"
