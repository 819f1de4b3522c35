// SPDX-License-Identifier: MIT
// ROS stores a scan's angles as float32. A laser's angles are simple fractions of pi (1 degree,
// 0.25 degree, 360/1024 degree, -90 degrees); this recovers the double a float32 angle was
// rounded from when it is one, so bearings are as exact as in a text log.
#pragma once

namespace slam2d::bag {

/// The fraction p/q * pi (q <= 2880, the first found by increasing q) whose float32 rounding is
/// `angle`, else `angle` as it is.
double RecoverAngle(float angle);

}  // namespace slam2d::bag
