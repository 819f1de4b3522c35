// SPDX-License-Identifier: MIT
// Deterministic gzip output with zlib.
#include <zlib.h>

#include "slam2d/core/error.h"
#include "slam2d/sim/simulator.h"

namespace slam2d::sim {

std::string GzipCompress(const std::string& data) {
  z_stream z{};
  // windowBits 15 + 16: a gzip wrapper; without deflateSetHeader zlib writes mtime 0, no name.
  if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw Error("gzip: deflateInit2 failed");
  }
  std::string out;
  out.resize(deflateBound(&z, static_cast<uLong>(data.size())) + 64);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&z, Z_FINISH);
  const std::size_t written = out.size() - z.avail_out;
  deflateEnd(&z);
  if (rc != Z_STREAM_END) throw Error("gzip: deflate failed");
  out.resize(written);
  return out;
}

}  // namespace slam2d::sim
