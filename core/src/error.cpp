// SPDX-License-Identifier: MIT
#include "slam2d/core/error.h"

#include <utility>

namespace slam2d {

ParseError::ParseError(std::string file, std::size_t line, std::string message)
    : Error(file + ":" + std::to_string(line) + ": " + message),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

}  // namespace slam2d
