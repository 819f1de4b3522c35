// SPDX-License-Identifier: MIT
// Bounds-checked little-endian reads from a byte span; every failure is an Error naming the
// file and the absolute byte offset where the field should have been.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "slam2d/core/error.h"

namespace slam2d::bag {

class ByteCursor {
 public:
  /// `base` is the absolute offset of data[0] in the file (for messages); `what` names the
  /// structure being read ("chunk", "Channel record", ...).
  ByteCursor(const std::uint8_t* data, std::size_t size, const std::string& file,
             std::uint64_t base, const char* what)
      : data_(data), size_(size), file_(file), base_(base), what_(what) {}

  std::size_t remaining() const { return size_ - pos_; }
  std::size_t position() const { return pos_; }
  std::uint64_t offset() const { return base_ + pos_; }
  const std::uint8_t* here() const { return data_ + pos_; }

  template <typename T>
  T Get() {
    Need(sizeof(T), "a field");
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));  // the files are little-endian, as is x86-64
    pos_ += sizeof(T);
    return v;
  }
  /// uint32 length + bytes (MCAP strings and byte arrays).
  std::string_view String() {
    const std::uint32_t n = Get<std::uint32_t>();
    Need(n, "a string");
    const std::string_view s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  void Skip(std::uint64_t n) {
    Need(n, "bytes to skip");
    pos_ += static_cast<std::size_t>(n);
  }
  [[noreturn]] void Fail(const std::string& message) const {
    throw Error(file_ + ": byte offset " + std::to_string(offset()) + ": " + what_ + ": " +
                message);
  }

 private:
  void Need(std::uint64_t n, const char* field) const {
    if (n > remaining()) {
      Fail(std::string(field) + " of " + std::to_string(n) + " bytes runs past its end (" +
           std::to_string(remaining()) + " bytes left)");
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  const std::string& file_;
  std::uint64_t base_;
  const char* what_;
  std::size_t pos_ = 0;
};

}  // namespace slam2d::bag
