// SPDX-License-Identifier: MIT
#include "slam2d/core/relations.h"

#include <cstdio>
#include <ostream>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/line_reader.h"

namespace slam2d {

std::vector<Relation> ReadRelations(const std::string& path) {
  LineReader lines(path);
  std::vector<Relation> relations;
  std::string line;
  while (lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.empty() || f[0].front() == '#') continue;
    if (f.size() != 8) {
      throw ParseError(path, lines.lineNumber(),
                       "relation needs 8 fields (t1 t2 x y z roll pitch yaw), found " +
                           std::to_string(f.size()) +
                           (lines.lastLineUnterminated() ? " (truncated last line?)" : ""));
    }
    static const char* kNames[8] = {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"};
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = ParseDouble(f[i], kNames[i], lines);
    relations.push_back({v[0], v[1], Pose2(v[2], v[3], v[7])});
  }
  return relations;
}

void WriteRelations(const std::string& path, const std::vector<Relation>& relations) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    char buf[256];
    for (const Relation& r : relations) {
      std::snprintf(buf, sizeof buf, "%.6f %.6f %.10g %.10g 0 0 0 %.10g\n", r.t1,
                    r.t2, r.T_1_2.x(), r.T_1_2.y(), r.T_1_2.theta());
      out << buf;
    }
  });
}

}  // namespace slam2d
