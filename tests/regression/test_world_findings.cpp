// SPDX-License-Identifier: MIT
// World-file inputs found by fuzz/fuzz_world: each is a clean ParseError, never a crash.
#include <gtest/gtest.h>

#include <string>

#include "regression_util.h"
#include "slam2d/sim/world.h"

namespace slam2d {
namespace {

using regression::ExpectParseError;

TEST(FuzzFindingsWorld, HugeCoordinatesAreRejectedOrHandled) {
  // Coordinates whose squares overflow: validation must not divide by zero or loop.
  try {
    sim::ParseWorld("wall 0 0 1e308 1e308\nstart 1e308 -1e308 0\n", "w.txt");
  } catch (const Error&) {
  }
  ExpectParseError([] { sim::ParseWorld("pillar 0 0 nan\n", "w.txt"); }, "w.txt");
}

}  // namespace
}  // namespace slam2d
