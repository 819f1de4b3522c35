// SPDX-License-Identifier: MIT
#include "cdr_writer.h"

#include <bit>
#include <cstdint>
#include <cstring>

namespace slam2d::bag {
namespace {

static_assert(std::endian::native == std::endian::little, "the CDR writer assumes little-endian");

class CdrWriter {
 public:
  CdrWriter() { out_.assign({'\0', '\1', '\0', '\0'}); }

  template <typename T>
  void Put(T v) {
    Align(sizeof(T));
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void String(const std::string& s) {
    Put(static_cast<std::uint32_t>(s.size() + 1));
    out_.append(s);
    out_.push_back('\0');
  }
  void Floats(const std::vector<float>& v) {
    Put(static_cast<std::uint32_t>(v.size()));
    for (float f : v) Put(f);
  }
  void Zeros(std::size_t doubles) {
    for (std::size_t i = 0; i < doubles; ++i) Put(0.0);
  }
  std::string Take() { return std::move(out_); }

 private:
  void Align(std::size_t n) {
    const std::size_t rel = out_.size() - 4;
    out_.append((n - rel % n) % n, '\0');
  }
  std::string out_;
};

void PutHeader(CdrWriter& w, RosTime stamp, const std::string& frame_id) {
  w.Put(static_cast<std::int32_t>(stamp.sec));
  w.Put(stamp.nsec);
  w.String(frame_id);
}

/// geometry_msgs Vector3/Point then Quaternion: 7 float64.
void PutTransform(CdrWriter& w, const Transform3& t) {
  for (double v : {t.x, t.y, t.z, t.qx, t.qy, t.qz, t.qw}) w.Put(v);
}

}  // namespace

std::string EncodeLaserScan(const ScanMessage& s) {
  CdrWriter w;
  PutHeader(w, s.stamp, s.frame_id);
  for (float v : {s.angle_min, s.angle_max, s.angle_increment, s.time_increment, s.scan_time,
                  s.range_min, s.range_max}) {
    w.Put(v);
  }
  w.Floats(s.ranges);
  w.Floats({});  // intensities
  return w.Take();
}

std::string EncodeOdometry(const OdometryMessage& o) {
  CdrWriter w;
  PutHeader(w, o.stamp, o.frame_id);
  w.String(o.child_frame_id);
  PutTransform(w, o.pose);
  w.Zeros(36);      // pose covariance
  w.Zeros(6 + 36);  // twist and its covariance
  return w.Take();
}

std::string EncodeTfMessage(const std::vector<TransformMessage>& transforms) {
  CdrWriter w;
  w.Put(static_cast<std::uint32_t>(transforms.size()));
  for (const TransformMessage& t : transforms) {
    PutHeader(w, t.stamp, t.parent);
    w.String(t.child);
    PutTransform(w, t.transform);
  }
  return w.Take();
}

}  // namespace slam2d::bag
