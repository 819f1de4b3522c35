#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The main job on the shipped default dataset (data/office): SLAM, then its scores against the
# simulator's exact ground truth. Usage: main-job.sh SLAM2D_BINARY OUTDIR
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
slam2d="$1"
out="$2/office"
data="$root/data/office"
"$slam2d" run "$data/log.clf.gz" -o "$out"
"$slam2d" eval "$out" --gt "$data/groundtruth.tum" --relations "$data/relations"
# The map in the ground truth's frame (SLAM's frame starts at the first odometry pose), scored
# cell by cell against the simulator's true occupancy raster.
"$slam2d" map "$data/log.clf.gz" "$out/trajectory.tum" --align-to "$data/groundtruth.tum" -o "$out/map_in_gt_frame" --no-png
"$slam2d" eval --map "$out/map_in_gt_frame.yaml" --map-gt "$data/groundtruth_map.yaml"
echo "slam2d: outputs in $out: trajectory.tum graph.g2o keyframes.tum map.pgm map.yaml map.png report.json"
