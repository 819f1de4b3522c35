// SPDX-License-Identifier: MIT
// The ground-truth occupancy map of a world.
#pragma once

#include "slam2d/core/map_image.h"
#include "slam2d/sim/world.h"

namespace slam2d::sim {

struct RasterOptions {
  double resolution = 0.05;  ///< m per cell
  double margin = 1.0;       ///< m of unknown border around the world's bounds
};

/// Rasterises a world into a MapImage (nav_msgs convention, row 0 at the smallest y): every
/// cell a wall or pillar boundary passes through is occupied (100); cells 4-connected to the
/// robot's start cell without crossing a wall are free (0); everything else (outside the
/// building, inside solids, closed-off rooms) is unknown (-1). Walls are traced at 1/8 cell
/// steps, so the occupied cells form a 4-connected barrier the flood fill cannot leak through.
MapImage RasterizeWorld(const World& world, const RasterOptions& options = {});

}  // namespace slam2d::sim
