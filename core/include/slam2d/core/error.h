// SPDX-License-Identifier: MIT
// The error types of slam2d. Every reader reports bad input as a ParseError.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace slam2d {

/// Base of every error slam2d throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input in a file: `what()` reads "FILE:LINE: message" (LINE is 1-based; 0 = whole file).
class ParseError : public Error {
 public:
  ParseError(std::string file, std::size_t line, std::string message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

}  // namespace slam2d
