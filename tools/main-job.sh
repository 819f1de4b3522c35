#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job on the shipped default dataset. Usage: main-job.sh SLAM2D_BINARY OUTDIR
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
slam2d="$1"
out="$2"
data="$root/data/office"
if "$slam2d" run --help >/dev/null 2>&1 && [ -f "$data/log.clf.gz" ]; then
  "$slam2d" run "$data/log.clf.gz" -o "$out/office"
  "$slam2d" eval "$out/office" --gt "$data/groundtruth.tum" --relations "$data/relations"
  echo "slam2d: outputs in $out/office (trajectory.tum, graph.g2o, map.pgm/.yaml/.png, report.json)"
else
  # Until the pipeline lands: describe the shipped data.
  for f in "$root"/data/*/log.clf.gz; do
    [ -f "$f" ] && "$slam2d" info "$f"
  done
fi
