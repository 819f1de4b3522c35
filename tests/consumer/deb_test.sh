#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `cpack -G DEB` of BUILD_DIR into a temporary folder, then what each package holds and
# depends on (dpkg-deb -c / -I): the runtime package the command and the shared libraries,
# with a Depends naming the Debian package of every library they load (dpkg -S of each
# DT_NEEDED, found independently of dpkg-shlibdeps); -dev the headers, static libraries, CMake
# files and slam2d.pc; python3-slam2d the module.
#   tests/consumer/deb_test.sh BUILD_DIR
set -euo pipefail
build="$1"
work="$(mktemp -d "${TMPDIR:-/tmp}/slam2d-deb-test.XXXXXX")"
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; exit 1; }
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build/CPackConfig.cmake")
fail() { echo "deb_test: $*"; exit 1; }

has() {  # has PACKAGE.deb PATH...: each path is in the package
  local pkg=$1 list
  shift
  list=$(dpkg-deb -c "$work/$pkg" | awk '{print $6}')
  for p in "$@"; do grep -qxF "./$p" <<<"$list" || fail "$pkg lacks $p"; done
}
lacks() {  # lacks PACKAGE.deb REGEX: no path matches
  if dpkg-deb -c "$work/$1" | awk '{print $6}' | grep -E "$2"; then fail "$1 holds $2"; fi
}
field() { dpkg-deb -f "$work/$1" "$2"; }

run="slam2d_${version}_amd64.deb"
dev="slam2d-dev_${version}_amd64.deb"
[ -f "$work/$run" ] || { ls "$work"; fail "no $run"; }
[ -f "$work/$dev" ] || fail "no $dev"
has "$run" usr/bin/slam2d "usr/lib/libslam2d_pipeline.so.${version}" \
    "usr/lib/libslam2d_core.so.${version}" usr/share/doc/slam2d/LICENSE
lacks "$run" '\.(h|a)$|cmake|pkgconfig'
has "$dev" usr/include/slam2d/pipeline/slam_pipeline.h usr/include/slam2d/core/pose2.h \
    usr/lib/libslam2d_pipeline.a usr/lib/libslam2d_pipeline.so usr/lib/cmake/slam2d/slam2dConfig.cmake \
    usr/lib/cmake/slam2d/slam2dConfigVersion.cmake usr/lib/pkgconfig/slam2d.pc
lacks "$dev" 'usr/bin|\.so\.'
[ "$(field "$run" Package)" = slam2d ] || fail "runtime package name"
[ "$(field "$run" Architecture)" = amd64 ] || fail "architecture"
[[ "$(field "$dev" Depends)" == *"slam2d (= ${version})"*"libeigen3-dev"* ]] || fail "-dev Depends"

# Every library the command and the shared libraries load is a Depends of the package.
depends=$(field "$run" Depends)
mkdir "$work/run"
dpkg-deb -x "$work/$run" "$work/run"
ldcache=$(ldconfig -p)
for elf in "$work/run/usr/bin/slam2d" "$work"/run/usr/lib/libslam2d_*.so.*; do
  for needed in $(readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    [[ "$needed" == libslam2d_* ]] && continue  # in the package itself
    path=$(awk -v n="$needed" '$1 == n && /x86-64/ {print $NF}' <<<"$ldcache" | sed -n 1p)
    [ -n "$path" ] || fail "$needed (of $(basename "$elf")) not found"
    owner=$( (dpkg -S "$(readlink -f "$path")" 2>/dev/null || dpkg -S "$path") | sed -n 1p |
             cut -d: -f1)
    [[ ", $depends," == *", $owner "* || ", $depends," == *", $owner,"* ]] ||
      fail "$(basename "$elf") loads $needed from $owner, which Depends ($depends) lacks"
  done
done

py="python3-slam2d_${version}_amd64.deb"
if [ -f "$work/$py" ]; then
  has "$py" usr/lib/python3/dist-packages/slam2d/__init__.py
  dpkg-deb -c "$work/$py" | grep -E 'usr/lib/python3/dist-packages/slam2d/_slam2d\..*\.so$' >/dev/null ||
    fail "$py lacks the compiled module"
  [[ "$(field "$py" Depends)" == *python3-numpy* ]] || fail "$py Depends lacks python3-numpy"
fi
echo "deb_test: $(cd "$work" && ls ./*.deb | tr '\n' ' ')ok in $(( $(date +%s) - start )) s"
echo "deb_test: $run Depends: $depends"
