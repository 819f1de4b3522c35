// SPDX-License-Identifier: MIT
// Outputs are written to a temporary file beside the target and renamed into place, so a
// reader never sees a half-written file and an interrupted run leaves the previous one.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace slam2d {

/// Calls `fill` with a stream on `path`.tmp.<pid>, checks the stream, then renames it over
/// `path`. Throws slam2d::Error (and removes the temporary) on any failure.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& fill);
/// Same for binary content already in memory.
void WriteBytesAtomically(const std::string& path, const std::string& bytes);

}  // namespace slam2d
