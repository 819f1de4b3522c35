// SPDX-License-Identifier: MIT
#include "cdr.h"

#include <bit>
#include <cstring>

#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

class CdrReader {
 public:
  CdrReader(std::string_view data, const CdrSource& source) : data_(data), source_(source) {
    if (data.size() < 4)
      Fail("payload of " + std::to_string(data.size()) + " bytes has no encapsulation header");
    const auto kind = static_cast<std::uint8_t>(data[1]);
    if (data[0] != 0 || (kind != 0x00 && kind != 0x01 && kind != 0x06 && kind != 0x07)) {
      Fail("encapsulation " + std::to_string(static_cast<int>(static_cast<std::uint8_t>(data[0]))) +
           "," + std::to_string(static_cast<int>(kind)) + " is not plain CDR (XCDR1 or XCDR2)");
    }
    big_endian_ = kind == 0x00 || kind == 0x06;
    max_align_ = kind >= 0x06 ? 4 : 8;
    pos_ = 4;
  }

  template <typename T>
  T Get() {
    Align(sizeof(T));
    Need(sizeof(T), "a field");
    T v;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (big_endian_) v = Swap(v);
    return v;
  }
  std::string String() {
    const std::uint32_t n = Get<std::uint32_t>();
    Need(n, "a string");
    std::size_t len = n;
    if (len > 0 && data_[pos_ + len - 1] == '\0') --len;  // the terminating NUL
    std::string s(data_.data() + pos_, len);
    pos_ += n;
    return s;
  }
  /// A sequence's element count, checked against the bytes left.
  std::uint32_t Count(std::size_t element_bytes) {
    const std::uint32_t n = Get<std::uint32_t>();
    if (static_cast<std::uint64_t>(n) * element_bytes > data_.size() - pos_) {
      Fail("sequence of " + std::to_string(n) + " elements runs past the payload's end");
    }
    return n;
  }
  std::vector<float> Floats() {
    const std::uint32_t n = Count(4);
    std::vector<float> v(n);
    if (n != 0) Align(4);
    for (float& f : v) f = Get<float>();
    return v;
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(source_.file + ": " + source_.unit + " " + std::to_string(source_.offset) + ": " +
                source_.topic + " message: CDR: " + message);
  }

 private:
  template <typename T>
  static T Swap(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  void Align(std::size_t n) {
    const std::size_t a = n < max_align_ ? n : max_align_;
    const std::size_t rel = pos_ - 4;
    const std::size_t pad = (a - rel % a) % a;
    Need(pad, "padding");
    pos_ += pad;
  }
  void Need(std::size_t n, const char* what) const {
    if (n > data_.size() - pos_) {
      Fail(std::string(what) + " at byte " + std::to_string(pos_) +
           " runs past the payload's end (" + std::to_string(data_.size()) + " bytes)");
    }
  }

  std::string_view data_;
  const CdrSource& source_;
  std::size_t pos_ = 0;
  std::size_t max_align_ = 8;
  bool big_endian_ = false;
};

struct Header {
  RosTime stamp;
  std::string frame_id;
};

Header ReadHeader(CdrReader& r) {
  Header h;
  h.stamp.sec = r.Get<std::int32_t>();
  h.stamp.nsec = r.Get<std::uint32_t>();
  h.frame_id = r.String();
  return h;
}

/// geometry_msgs Vector3/Point then Quaternion: 7 float64.
Transform3 ReadTransform(CdrReader& r) {
  Transform3 t;
  t.x = r.Get<double>();
  t.y = r.Get<double>();
  t.z = r.Get<double>();
  t.qx = r.Get<double>();
  t.qy = r.Get<double>();
  t.qz = r.Get<double>();
  t.qw = r.Get<double>();
  return t;
}

}  // namespace

ScanMessage DecodeLaserScan(std::string_view payload, const CdrSource& source) {
  CdrReader r(payload, source);
  ScanMessage s;
  Header h = ReadHeader(r);
  s.stamp = h.stamp;
  s.frame_id = std::move(h.frame_id);
  s.angle_min = r.Get<float>();
  s.angle_max = r.Get<float>();
  s.angle_increment = r.Get<float>();
  s.time_increment = r.Get<float>();
  s.scan_time = r.Get<float>();
  s.range_min = r.Get<float>();
  s.range_max = r.Get<float>();
  s.ranges = r.Floats();
  return s;  // intensities are not used
}

OdometryMessage DecodeOdometry(std::string_view payload, const CdrSource& source) {
  CdrReader r(payload, source);
  OdometryMessage o;
  Header h = ReadHeader(r);
  o.stamp = h.stamp;
  o.frame_id = std::move(h.frame_id);
  o.child_frame_id = r.String();
  o.pose = ReadTransform(r);
  return o;  // covariance and twist are not used
}

void DecodeTfMessage(std::string_view payload, const CdrSource& source, bool is_static,
                     std::vector<TransformMessage>& out) {
  CdrReader r(payload, source);
  // Each TransformStamped takes at least 4 + 4 + 4 + 4 + 56 bytes.
  const std::uint32_t n = r.Count(72);
  for (std::uint32_t i = 0; i < n; ++i) {
    TransformMessage m;
    Header h = ReadHeader(r);
    m.stamp = h.stamp;
    m.parent = std::move(h.frame_id);
    m.child = r.String();
    m.transform = ReadTransform(r);
    m.is_static = is_static;
    out.push_back(std::move(m));
  }
}

}  // namespace slam2d::bag
