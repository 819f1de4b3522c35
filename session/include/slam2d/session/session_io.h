// SPDX-License-Identifier: MIT
// The session file (`session.slam2d`): a binary file of checksummed sections (docs/session.md).
#pragma once

#include <string>

#include "slam2d/session/session.h"

namespace slam2d {

/// The file's bytes: header (magic, version, section count), then sections (tag, length,
/// payload, CRC-32 of the payload), little-endian, IEEE-754 doubles.
std::string SerializeSession(const Session& session);
/// Parses SerializeSession's bytes; `file` names them in errors. Throws ParseError
/// "FILE:0: byte OFFSET, section TAG: what is wrong" on a bad magic, a newer version, a
/// truncated file, a checksum mismatch or a malformed section.
Session ParseSession(const std::string& bytes, const std::string& file);

/// Writes `path` atomically (temporary file, then rename).
void WriteSession(const std::string& path, const Session& session);
/// Reads `path` (ParseSession's errors; a missing file is an Error naming it).
Session ReadSession(const std::string& path);

}  // namespace slam2d
