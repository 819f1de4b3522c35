#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The installed package as a user meets it: `cmake --install` of BUILD_DIR into a temporary
# prefix, then, against that prefix only,
#   - tests/consumer (find_package(slam2d), slam2d::pipeline shared and static) built and run
#     on the office log's first scans,
#   - the same program built with `pkg-config --cflags --libs slam2d`,
#   - the installed slam2d command and the Python module imported from the prefix.
#   tests/consumer/install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"
src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/slam2d-install-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
start=$(date +%s)
cmake --install "$build" --prefix "$prefix" >/dev/null
log="$src/data/office/log.clf.gz"
gt="$src/data/office/groundtruth.tum"

for f in bin/slam2d include/slam2d/pipeline/slam_pipeline.h include/slam2d/core/pose2.h \
         lib/cmake/slam2d/slam2dConfig.cmake lib/pkgconfig/slam2d.pc share/doc/slam2d/LICENSE; do
  [ -e "$prefix/$f" ] || { echo "install_test: $f not installed"; exit 1; }
done
# No third-party header but Eigen's in the public headers: nothing includes CHOLMOD, PCL, ROS.
if grep -rlE '#include [<"](cholmod|pcl/|ros/|rosbag/|nanoflann|yaml-cpp|sqlite|pybind11)' \
     "$prefix/include/slam2d"; then
  echo "install_test: a public header includes a private dependency"; exit 1
fi

# CMake consumer, prefix only (CMAKE_FIND_USE_PACKAGE_REGISTRY off: not the build tree).
cmake -S "$src/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_BUILD_TYPE= >/dev/null
cmake --build "$work/consumer" -j1 >/dev/null
for exe in slam2d_consumer slam2d_consumer_static; do
  out="$("$work/consumer/$exe" "$log" "$gt" 300)"
  echo "install_test: $exe: $out"
  [[ "$out" == "consumer: 300 scans, "* ]] || { echo "install_test: unexpected output"; exit 1; }
done
# The shared one finds its libraries in the prefix, not in the build tree.
if ldd "$work/consumer/slam2d_consumer" | grep -F "$build/"; then
  echo "install_test: slam2d_consumer loads libraries from the build tree"; exit 1
fi
ldd "$work/consumer/slam2d_consumer" | grep -F "$prefix/lib/libslam2d_pipeline.so" >/dev/null ||
  { echo "install_test: slam2d_consumer does not load the prefix's libslam2d_pipeline.so"; exit 1; }

# pkg-config consumer (shared libraries; the prefix's lib folder as run path).
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
# shellcheck disable=SC2046
g++ -std=c++20 "$src/tests/consumer/consumer.cpp" -o "$work/pc_consumer" \
  $(pkg-config --cflags --libs slam2d) -Wl,-rpath,"$prefix/lib"
echo "install_test: pkg-config build: $("$work/pc_consumer" "$log" "$gt" 100)"

# The installed command and the Python module from the prefix.
"$prefix/bin/slam2d" --help >/dev/null
if [ -d "$prefix/lib/python3/dist-packages/slam2d" ]; then
  PYTHONPATH="$prefix/lib/python3/dist-packages" "${SLAM2D_PYTHON:-/usr/bin/python3}" -c "
import sys, slam2d
assert slam2d.__file__.startswith('$prefix/'), slam2d.__file__
scans = list(slam2d.LogReader('$log'))
print('install_test: python: slam2d', slam2d.__version__, 'from the prefix read', len(scans), 'scans')
assert len(scans) == 4020
"
fi
echo "install_test: ok in $(( $(date +%s) - start )) s"
