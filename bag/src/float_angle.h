// SPDX-License-Identifier: MIT
// ROS stores a scan's angles as float32. A laser's angles are simple fractions of pi (1 degree,
// 0.25 degree, 360/1024 degree, -90 degrees); this recovers the double a float32 angle was
// rounded from when it is one, so bearings are as exact as in a text log. Either way the result
// rounds to the stored float: it is never less exact than the bag.
#pragma once

namespace slam2d::bag {

/// The fraction p/q * pi (q <= 2880, the first found by increasing q) whose float32 rounding is
/// `angle`, else `angle` as it is.
double RecoverAngle(float angle);

/// The shortest decimal (at most 9 significant digits) whose float32 rounding is `value`: a
/// range limit written as 81.83 in a driver's configuration reads as 81.83, not 81.8300018.
double RecoverDecimal(float value);

}  // namespace slam2d::bag
