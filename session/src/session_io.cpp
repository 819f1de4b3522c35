// SPDX-License-Identifier: MIT
// The session file: header, then checksummed sections (docs/session.md).
#include "slam2d/session/session_io.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

static_assert(std::endian::native == std::endian::little, "the session format is little-endian");

constexpr std::array<char, 8> kMagic = {'S', 'L', 'A', 'M', '2', 'D', 'S', 'N'};
constexpr std::size_t kHeaderSize = 20;  // magic, version, section count, header CRC
constexpr const char* kSectionTags[] = {"LASR", "CONF", "KEYF", "EDGE", "FIXD"};

std::uint32_t Crc32(const char* data, std::size_t size) {
  return static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(data), static_cast<uInt>(size)));
}

/// Where a Writer's bytes go: a string, a count (the sections' lengths before they are
/// written), or a stream through a buffer that keeps the CRC-32 of what passed.
struct StringSink {
  std::string bytes;
  void Append(const char* data, std::size_t size) { bytes.append(data, size); }
};
struct CountSink {
  std::uint64_t bytes = 0;
  void Append(const char* /*data*/, std::size_t size) { bytes += size; }
};
class StreamSink {
 public:
  explicit StreamSink(std::ostream& os) : os_(os) {}
  void Append(const char* data, std::size_t size) {
    if (buffer_.size() + size > kBuffer) Flush();
    buffer_.append(data, size);
  }
  /// Writes what is buffered; returns the CRC-32 of everything appended so far.
  std::uint32_t Flush() {
    crc_ = crc32(crc_, reinterpret_cast<const Bytef*>(buffer_.data()), static_cast<uInt>(buffer_.size()));
    os_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    return static_cast<std::uint32_t>(crc_);
  }

 private:
  static constexpr std::size_t kBuffer = 1 << 16;
  std::ostream& os_;
  std::string buffer_;
  uLong crc_ = crc32(0L, Z_NULL, 0);
};

/// Appends little-endian values to its sink.
template <typename Sink>
class Writer {
 public:
  explicit Writer(Sink& sink) : sink_(sink) {}
  template <typename T>
  void Put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    sink_.Append(b, sizeof(T));
  }
  void PutPose(const Pose2& p) {
    Put(p.x());
    Put(p.y());
    Put(p.theta());
  }
  void PutMatrix(const Eigen::Matrix3d& m) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Put(m(r, c));
  }
  void PutPoints(const PointCloud2& points) {
    Put<std::uint64_t>(points.size());
    for (const Eigen::Vector2d& p : points) {
      Put(p.x());
      Put(p.y());
    }
  }
  void PutBytes(const std::string& s) { sink_.Append(s.data(), s.size()); }

 private:
  Sink& sink_;
};

/// Reads one section's payload; errors name the file, the byte offset and the section.
class Reader {
 public:
  Reader(const std::string& file, const char* data, std::size_t size, std::size_t base,
         std::string tag)
      : file_(file), data_(data), size_(size), base_(base), tag_(std::move(tag)) {}

  [[noreturn]] void Fail(const std::string& what) const {
    std::ostringstream os;
    os << "byte " << base_ + pos_ << ", section " << tag_ << ": " << what;
    throw ParseError(file_, 0, os.str());
  }
  template <typename T>
  T Get() {
    if (size_ - pos_ < sizeof(T)) Fail("ends inside a value (damaged section)");
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  /// A count of items of `item_size` bytes each that must fit in what is left.
  std::size_t Count(std::size_t item_size) {
    const auto n = Get<std::uint64_t>();
    if (n > (size_ - pos_) / item_size) Fail("a count of " + std::to_string(n) + " is too large");
    return static_cast<std::size_t>(n);
  }
  Pose2 GetPose() {
    const double x = Get<double>(), y = Get<double>(), t = Get<double>();
    return {x, y, t};
  }
  Eigen::Matrix3d GetMatrix() {
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = Get<double>();
    return m;
  }
  PointCloud2 GetPoints() {
    PointCloud2 points(Count(16));  // Count checked that they fit: copied without more checks
    for (Eigen::Vector2d& p : points) {
      std::memcpy(p.data(), data_ + pos_, 16);
      pos_ += 16;
    }
    return points;
  }
  std::vector<float> GetFloats() {
    std::vector<float> values(Count(sizeof(float)));
    if (!values.empty()) std::memcpy(values.data(), data_ + pos_, values.size() * sizeof(float));
    pos_ += values.size() * sizeof(float);
    return values;
  }
  std::string Rest() {
    std::string s(data_ + pos_, size_ - pos_);
    pos_ = size_;
    return s;
  }
  void ExpectEnd() const {
    if (pos_ != size_) Fail(std::to_string(size_ - pos_) + " bytes left over after its content");
  }

 private:
  const std::string& file_;
  const char* data_;
  std::size_t size_, base_, pos_ = 0;
  std::string tag_;
};

template <typename Sink>
void PutKeyframe(Writer<Sink>& w, const SessionKeyframe& k) {
  w.template Put<std::int64_t>(k.id.value);
  w.template Put<std::uint64_t>(k.scan_index);
  w.Put(k.timestamp);
  w.PutPose(k.pose);
  w.Put(k.path_distance);
  w.PutMatrix(k.edge_cov);
  w.PutPoints(k.points);
  w.PutPoints(k.moved_points);
  w.PutPose(k.view.T_robot_sensor);
  w.Put(k.view.angle_min);
  w.Put(k.view.angle_increment);
  w.template Put<std::uint64_t>(k.view.ranges.size());
  for (float r : k.view.ranges) w.Put(r);
}

SessionKeyframe GetKeyframe(Reader& r) {
  SessionKeyframe k;
  k.id = NodeId(r.Get<std::int64_t>());
  k.scan_index = static_cast<std::size_t>(r.Get<std::uint64_t>());
  k.timestamp = r.Get<double>();
  k.pose = r.GetPose();
  k.path_distance = r.Get<double>();
  k.edge_cov = r.GetMatrix();
  k.points = r.GetPoints();
  k.moved_points = r.GetPoints();
  k.view.T_robot_sensor = r.GetPose();
  k.view.angle_min = r.Get<double>();
  k.view.angle_increment = r.Get<double>();
  k.view.ranges = r.GetFloats();
  return k;
}

/// Appends section `tag`'s payload to `sink`.
template <typename Sink>
void PutSection(Sink& sink, const Session& s, const std::string& tag) {
  Writer<Sink> w(sink);
  if (tag == "LASR") {
    w.Put(s.laser.beams);
    w.Put(s.laser.angle_min);
    w.Put(s.laser.angle_increment);
    w.Put(s.laser.max_range);
  } else if (tag == "CONF") {
    w.PutBytes(s.config_yaml);
  } else if (tag == "KEYF") {
    w.template Put<std::uint64_t>(s.keyframes.size());
    for (const SessionKeyframe& k : s.keyframes) PutKeyframe(w, k);
  } else if (tag == "EDGE") {
    w.template Put<std::uint64_t>(s.edges.size());
    for (const Edge& e : s.edges) {
      w.template Put<std::int64_t>(e.from.value);
      w.template Put<std::int64_t>(e.to.value);
      w.PutPose(e.measurement);
      w.PutMatrix(e.information);
      w.template Put<std::uint8_t>(static_cast<std::uint8_t>(e.kind));
    }
  } else {  // FIXD
    w.template Put<std::uint64_t>(s.fixed.size());
    for (NodeId id : s.fixed) w.template Put<std::int64_t>(id.value);
  }
}

/// The header: magic, version, section count, and their CRC-32.
std::string Header(const Session& session) {
  StringSink h;
  Writer<StringSink> w(h);
  w.PutBytes(std::string(kMagic.begin(), kMagic.end()));
  w.template Put<std::uint32_t>(session.version);
  w.template Put<std::uint32_t>(std::size(kSectionTags));
  w.template Put<std::uint32_t>(Crc32(h.bytes.data(), h.bytes.size()));
  return std::move(h.bytes);
}

/// The section's tag and length, for its payload to follow.
std::string SectionHead(const std::string& tag, std::uint64_t length) {
  StringSink h;
  Writer<StringSink> w(h);
  w.PutBytes(tag);
  w.template Put<std::uint64_t>(length);
  return std::move(h.bytes);
}

void ParseSection(Reader& r, const std::string& tag, Session& s) {
  if (tag == "LASR") {
    s.laser.beams = r.Get<std::uint32_t>();
    s.laser.angle_min = r.Get<double>();
    s.laser.angle_increment = r.Get<double>();
    s.laser.max_range = r.Get<double>();
  } else if (tag == "CONF") {
    s.config_yaml = r.Rest();
  } else if (tag == "KEYF") {
    s.keyframes.resize(r.Count(8));
    for (SessionKeyframe& k : s.keyframes) k = GetKeyframe(r);
  } else if (tag == "EDGE") {
    s.edges.resize(r.Count(8));
    for (Edge& e : s.edges) {
      e.from = NodeId(r.Get<std::int64_t>());
      e.to = NodeId(r.Get<std::int64_t>());
      e.measurement = r.GetPose();
      e.information = r.GetMatrix();
      const auto kind = r.Get<std::uint8_t>();
      if (kind > static_cast<std::uint8_t>(EdgeKind::kLoopClosure)) {
        r.Fail("edge kind " + std::to_string(kind) + " is unknown");
      }
      e.kind = static_cast<EdgeKind>(kind);
    }
  } else {  // FIXD
    s.fixed.resize(r.Count(8));
    for (NodeId& id : s.fixed) id = NodeId(r.Get<std::int64_t>());
  }
  r.ExpectEnd();
}

}  // namespace

std::string SerializeSession(const Session& session) {
  std::string out = Header(session);
  for (const char* tag : kSectionTags) {
    StringSink payload;
    PutSection(payload, session, tag);
    StringSink tail;
    Writer<StringSink>(tail).Put<std::uint32_t>(Crc32(payload.bytes.data(), payload.bytes.size()));
    out += SectionHead(tag, payload.bytes.size()) + payload.bytes + tail.bytes;
  }
  return out;
}

Session ParseSession(const std::string& bytes, const std::string& file) {
  Reader header(file, bytes.data(), std::min(bytes.size(), kHeaderSize), 0, "header");
  if (bytes.size() < kMagic.size() ||
      std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    header.Fail("not a slam2d session file (its first bytes are not \"SLAM2DSN\")");
  }
  if (bytes.size() < kHeaderSize) header.Fail("the file ends inside its header (truncated)");

  Session s;
  std::memcpy(&s.version, bytes.data() + 8, 4);
  std::uint32_t sections = 0, crc = 0;
  std::memcpy(&sections, bytes.data() + 12, 4);
  std::memcpy(&crc, bytes.data() + 16, 4);
  if (crc != Crc32(bytes.data(), 16)) header.Fail("header checksum mismatch (damaged file)");
  if (s.version == 0 || s.version > kSessionFormatVersion) {
    header.Fail("format version " + std::to_string(s.version) +
                " (this slam2d reads versions 1 to " + std::to_string(kSessionFormatVersion) +
                ": written by a newer slam2d?)");
  }
  std::set<std::string> seen;
  std::size_t pos = kHeaderSize;
  for (std::uint32_t i = 0; i < sections; ++i) {
    std::ostringstream number;
    number << '#' << i + 1;
    Reader at(file, bytes.data() + pos, bytes.size() - pos, pos, number.str());
    if (bytes.size() - pos < 12) at.Fail("the file ends inside a section header (truncated)");
    const std::string tag(bytes.data() + pos, 4);
    std::uint64_t length = 0;
    std::memcpy(&length, bytes.data() + pos + 4, 8);
    Reader named(file, bytes.data() + pos, bytes.size() - pos, pos, tag);
    if (std::find(std::begin(kSectionTags), std::end(kSectionTags), tag) ==
        std::end(kSectionTags)) {
      named.Fail("unknown section tag (damaged file)");
    }
    if (!seen.insert(tag).second) named.Fail("the section appears twice");
    if (bytes.size() - pos - 12 < 4 || length > bytes.size() - pos - 16) {
      named.Fail("the section's " + std::to_string(length) +
                 " bytes run past the end of the file (truncated)");
    }
    const char* payload = bytes.data() + pos + 12;
    std::uint32_t stored = 0;
    std::memcpy(&stored, payload + length, 4);
    if (stored != Crc32(payload, static_cast<std::size_t>(length))) {
      named.Fail("checksum mismatch (damaged file)");
    }
    Reader r(file, payload, static_cast<std::size_t>(length), pos + 12, tag);
    ParseSection(r, tag, s);
    pos += 16 + static_cast<std::size_t>(length);
  }
  for (const char* tag : kSectionTags) {
    if (!seen.count(tag)) {
      Reader(file, bytes.data(), bytes.size(), pos, tag).Fail("missing (truncated file?)");
    }
  }
  if (pos != bytes.size()) {
    Reader(file, bytes.data(), bytes.size(), pos, "end")
        .Fail("trailing bytes after the last section");
  }
  return s;
}

void WriteSession(const std::string& path, const Session& session) {
  // Streamed: each section measured first, then written through a small buffer that keeps
  // its checksum (the file is never whole in memory).
  WriteFileAtomically(path, [&](std::ostream& os) {
    const std::string header = Header(session);
    os.write(header.data(), static_cast<std::streamsize>(header.size()));
    for (const char* tag : kSectionTags) {
      CountSink length;
      PutSection(length, session, tag);
      const std::string head = SectionHead(tag, length.bytes);
      os.write(head.data(), static_cast<std::streamsize>(head.size()));
      StreamSink payload(os);
      PutSection(payload, session, tag);
      StringSink crc;
      Writer<StringSink>(crc).Put<std::uint32_t>(payload.Flush());
      os.write(crc.bytes.data(), static_cast<std::streamsize>(crc.bytes.size()));
    }
  });
}

Session ReadSession(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open the session file");
  const std::streamoff size = in.tellg();
  if (size < 0) throw Error(path + ": cannot read the session file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  // One read of the whole file (an istreambuf_iterator copy goes a byte at a time).
  if (!in.read(bytes.data(), size)) throw Error(path + ": cannot read the session file");
  return ParseSession(bytes, path);
}

}  // namespace slam2d
