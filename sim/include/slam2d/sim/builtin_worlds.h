// SPDX-License-Identifier: MIT
// The worlds that ship with the simulator, each with its robot tour.
#pragma once

#include <string>
#include <vector>

#include "slam2d/sim/world.h"

namespace slam2d::sim {

/// Names accepted by BuiltinWorld:
/// - "office": a 24 x 16 m office floor, two blocks of rooms around a figure-eight of 2 m
///   corridors, furniture, a lab with two pillars and two doors (a third, small loop); the
///   tour drives both loops and enters four rooms, ~4000 scans at 10 Hz.
/// - "corridor": an 80 x 2.2 m featureless corridor driven to the end and back: along the
///   corridor ICP is degenerate wherever the end walls are beyond the lidar's range.
/// - "hall": a 40 x 30 m hall with a 7 x 5 grid of round pillars, driven in a lawnmower
///   pattern and back to the start.
/// - "building": a 60 x 40 m floor, six blocks between 2.5 m corridors with door recesses: a
///   190 m outer loop and inner loops.
std::vector<std::string> BuiltinWorldNames();

/// The built-in world `name` (validated); throws Error for an unknown name.
World BuiltinWorld(const std::string& name);

}  // namespace slam2d::sim
