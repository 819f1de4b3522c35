// SPDX-License-Identifier: MIT
#include "slam2d/core/line_reader.h"

#include <zlib.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "slam2d/core/error.h"

namespace slam2d {

struct LineReader::Impl {
  gzFile file = nullptr;
  std::string buffer;  // decompressed bytes not yet returned
  std::size_t pos = 0;
  bool eof = false;
};

LineReader::LineReader(std::string path, std::size_t max_line_bytes)
    : impl_(std::make_unique<Impl>()), path_(std::move(path)), max_line_bytes_(max_line_bytes) {
  // gzopen reads plain files transparently.
  impl_->file = gzopen(path_.c_str(), "rb");
  if (impl_->file == nullptr) {
    throw ParseError(path_, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  gzbuffer(impl_->file, 1 << 17);
}

LineReader::~LineReader() {
  if (impl_ && impl_->file != nullptr) gzclose(impl_->file);
}

bool LineReader::Next(std::string& line) {
  line.clear();
  Impl& s = *impl_;
  for (;;) {
    if (s.pos < s.buffer.size()) {
      const char* begin = s.buffer.data() + s.pos;
      const void* nl = std::memchr(begin, '\n', s.buffer.size() - s.pos);
      const std::size_t take =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : s.buffer.size() - s.pos;
      if (line.size() + take > max_line_bytes_) {
        throw ParseError(path_, line_number_ + 1,
                         "line longer than " + std::to_string(max_line_bytes_) + " bytes");
      }
      line.append(begin, take);
      s.pos += take;
      if (nl) {
        ++s.pos;
        ++line_number_;
        unterminated_ = false;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        return true;
      }
    }
    if (s.eof) {
      if (line.empty()) return false;
      ++line_number_;
      unterminated_ = true;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return true;
    }
    s.buffer.resize(1 << 17);
    s.pos = 0;
    const int n = gzread(s.file, s.buffer.data(), static_cast<unsigned>(s.buffer.size()));
    if (n < 0) {
      int err = 0;
      const char* msg = gzerror(s.file, &err);
      throw ParseError(path_, line_number_ + 1, std::string("read error: ") + msg);
    }
    s.buffer.resize(static_cast<std::size_t>(n));
    if (n == 0) {
      // gzread returns 0 at end of file, and also when a gzip stream is cut short.
      int err = 0;
      const char* msg = gzerror(s.file, &err);
      if (err != Z_OK && err != Z_STREAM_END) {
        throw ParseError(path_, line_number_ + 1, std::string("decompression error: ") + msg);
      }
      s.eof = true;
    }
  }
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i >= line.size()) break;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

double ParseDouble(std::string_view field, const char* what, const LineReader& where,
                   bool allow_non_finite) {
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (!field.empty() && *begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec == std::errc::result_out_of_range) {
    throw ParseError(where.path(), where.lineNumber(),
                     std::string(what) + " out of range: '" + std::string(field) + "'");
  }
  if (ec != std::errc() || ptr != end) {
    throw ParseError(where.path(), where.lineNumber(),
                     std::string(what) + " is not a number: '" + std::string(field) + "'");
  }
  if (!allow_non_finite && !std::isfinite(value)) {
    throw ParseError(where.path(), where.lineNumber(),
                     std::string(what) + " is not finite: '" + std::string(field) + "'");
  }
  return value;
}

long long ParseInt(std::string_view field, const char* what, const LineReader& where,
                   long long min, long long max) {
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || ptr != field.data() + field.size()) {
    throw ParseError(where.path(), where.lineNumber(),
                     std::string(what) + " is not an integer in range: '" + std::string(field) + "'");
  }
  if (value < min || value > max) {
    throw ParseError(where.path(), where.lineNumber(),
                     std::string(what) + " " + std::to_string(value) + " outside [" +
                         std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return value;
}

}  // namespace slam2d
