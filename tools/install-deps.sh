#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages slam2d needs (with sudo when not root).
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libsuitesparse-dev libnanoflann-dev libpcl-dev
  libgtest-dev libbenchmark-dev libceres-dev
  libcli11-dev libyaml-cpp-dev libpng-dev libcairo2-dev libfontconfig-dev fonts-dejavu-core libtinyxml2-dev nlohmann-json3-dev zlib1g-dev
  clang-14 libclang-rt-14-dev
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libtf2-msgs-dev
  python3-rosbag python3-sensor-msgs python3-nav-msgs python3-tf2-msgs libzstd-dev liblz4-dev libsqlite3-dev
  python3-dev python3-pybind11 python3-numpy python3-pytest file
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "slam2d: all Debian packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "slam2d: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
