// SPDX-License-Identifier: MIT
// Kümmerle et al. 2009 relations files: ground-truth relative poses between scan timestamps.
#pragma once

#include <string>
#include <vector>

#include "slam2d/core/pose2.h"

namespace slam2d {

/// The pose of the scan stamped t2 in the frame of the scan stamped t1.
struct Relation {
  double t1 = 0.0;
  double t2 = 0.0;
  Pose2 T_1_2;
};

/// Reads `t1 t2 x y z roll pitch yaw` lines; throws ParseError on bad lines.
std::vector<Relation> ReadRelations(const std::string& path);
/// Writes a relations file atomically.
void WriteRelations(const std::string& path, const std::vector<Relation>& relations);

}  // namespace slam2d
