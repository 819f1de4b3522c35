// SPDX-License-Identifier: MIT
// Streams the lines of a text file, plain or gzip-compressed, with bounded memory.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace slam2d {

/// Reads a file line by line; gzip-compressed files are decompressed transparently (zlib).
/// Memory is bounded by the longest line, itself capped by `max_line_bytes`.
class LineReader {
 public:
  static constexpr std::size_t kDefaultMaxLineBytes = std::size_t{64} << 20;
  /// Opens `path`; throws slam2d::ParseError (line 0) when it cannot be opened.
  explicit LineReader(std::string path, std::size_t max_line_bytes = kDefaultMaxLineBytes);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Next line without its end-of-line ("\n" or "\r\n"); false at end of file. Throws
  /// ParseError on a line longer than the cap or on a read/decompression error.
  bool Next(std::string& line);
  /// 1-based number of the line last returned.
  std::size_t lineNumber() const { return line_number_; }
  /// True when the last line returned had no final newline (a truncated file).
  bool lastLineUnterminated() const { return unterminated_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::size_t max_line_bytes_;
  std::size_t line_number_ = 0;
  bool unterminated_ = false;
};

/// Splits on spaces and tabs, skipping empty fields.
std::vector<std::string_view> SplitFields(std::string_view line);

/// Parses a number; throws ParseError naming `what`, the file and the line. NaN and infinity
/// are rejected unless `allow_non_finite`.
double ParseDouble(std::string_view field, const char* what, const LineReader& where,
                   bool allow_non_finite = false);
/// Parses an integer in [min, max]; throws ParseError otherwise.
long long ParseInt(std::string_view field, const char* what, const LineReader& where,
                   long long min, long long max);

}  // namespace slam2d
