// SPDX-License-Identifier: MIT
#include "slam2d/eval/map_quality.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "slam2d/core/error.h"

namespace slam2d {
namespace {

enum class Cell : std::uint8_t { kUnknown, kFree, kOccupied };

struct Classified {
  const MapImage* map;
  std::vector<Cell> cells;
  std::vector<std::uint8_t> near_occupied;  // occupied within the tolerance (dilated)
  std::vector<std::uint8_t> near_known;     // free or occupied within the tolerance
};

/// Chessboard dilation by `t` cells, separable: rows then columns.
std::vector<std::uint8_t> Dilate(const std::vector<std::uint8_t>& in, int w, int h, int t) {
  std::vector<std::uint8_t> rows(in.size(), 0), out(in.size(), 0);
  for (int r = 0; r < h; ++r) {
    for (int col = 0; col < w; ++col) {
      if (!in[static_cast<std::size_t>(r) * w + col]) continue;
      for (int d = std::max(0, col - t); d <= std::min(w - 1, col + t); ++d) {
        rows[static_cast<std::size_t>(r) * w + d] = 1;
      }
    }
  }
  for (int r = 0; r < h; ++r) {
    for (int col = 0; col < w; ++col) {
      if (!rows[static_cast<std::size_t>(r) * w + col]) continue;
      for (int d = std::max(0, r - t); d <= std::min(h - 1, r + t); ++d) {
        out[static_cast<std::size_t>(d) * w + col] = 1;
      }
    }
  }
  return out;
}

Classified Classify(const MapImage& m, const MapQualityOptions& o, const char* what) {
  if (m.width <= 0 || m.height <= 0 ||
      m.cells.size() != static_cast<std::size_t>(m.width) * m.height) {
    throw Error(std::string("CompareMaps: ") + what + " map size does not match its cells");
  }
  if (!(m.resolution > 0.0) || !m.origin.allFinite()) {
    throw Error(std::string("CompareMaps: ") + what + " map has a bad resolution or origin");
  }
  const int free_int = static_cast<int>(std::lround(o.free_thresh * 100.0));
  const int occ_int = static_cast<int>(std::lround(o.occupied_thresh * 100.0));
  Classified c{&m, std::vector<Cell>(m.cells.size(), Cell::kUnknown), {}, {}};
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    const int v = m.cells[i];
    if (v < 0 || v > 100) continue;
    if (v >= occ_int) {
      c.cells[i] = Cell::kOccupied;
    } else if (v <= free_int) {
      c.cells[i] = Cell::kFree;
    }
  }
  std::vector<std::uint8_t> occ(m.cells.size()), known(m.cells.size());
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    occ[i] = c.cells[i] == Cell::kOccupied;
    known[i] = c.cells[i] != Cell::kUnknown;
  }
  c.near_occupied = Dilate(occ, m.width, m.height, o.tolerance_cells);
  c.near_known = Dilate(known, m.width, m.height, o.tolerance_cells);
  return c;
}

/// Index of the cell of `m` containing world point (x, y), or -1 outside.
std::ptrdiff_t Lookup(const MapImage& m, double x, double y) {
  const double fx = std::floor((x - m.origin.x()) / m.resolution);
  const double fy = std::floor((y - m.origin.y()) / m.resolution);
  if (!(fx >= 0 && fy >= 0 && fx < m.width && fy < m.height)) return -1;
  return static_cast<std::ptrdiff_t>(fy) * m.width + static_cast<std::ptrdiff_t>(fx);
}

}  // namespace

MapQuality CompareMaps(const MapImage& map, const MapImage& gt, const MapQualityOptions& options) {
  if (options.tolerance_cells < 0) throw Error("CompareMaps: tolerance_cells must be >= 0");
  const Classified a = Classify(map, options, "estimated");
  const Classified b = Classify(gt, options, "ground-truth");
  MapQuality q;
  for (int r = 0; r < map.height; ++r) {
    for (int col = 0; col < map.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(r) * map.width + col;
      if (a.cells[i] == Cell::kUnknown) continue;
      const double x = map.origin.x() + (col + 0.5) * map.resolution;
      const double y = map.origin.y() + (r + 0.5) * map.resolution;
      const std::ptrdiff_t j = Lookup(gt, x, y);
      if (a.cells[i] == Cell::kOccupied) {
        ++q.map_occupied;
        if (j >= 0 && b.near_occupied[static_cast<std::size_t>(j)]) ++q.true_positives;
      } else {
        ++q.map_free;
        if (j >= 0 && b.cells[static_cast<std::size_t>(j)] == Cell::kFree) ++q.free_matched;
      }
    }
  }
  for (int r = 0; r < gt.height; ++r) {
    for (int col = 0; col < gt.width; ++col) {
      const std::size_t i = static_cast<std::size_t>(r) * gt.width + col;
      if (b.cells[i] != Cell::kOccupied) continue;
      ++q.gt_occupied;
      const double x = gt.origin.x() + (col + 0.5) * gt.resolution;
      const double y = gt.origin.y() + (r + 0.5) * gt.resolution;
      const std::ptrdiff_t j = Lookup(map, x, y);
      if (j < 0 || !a.near_known[static_cast<std::size_t>(j)]) continue;
      ++q.gt_occupied_observed;
      if (a.near_occupied[static_cast<std::size_t>(j)]) ++q.gt_matched;
    }
  }
  auto ratio = [](std::size_t num, std::size_t den) {
    return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den);
  };
  q.precision = ratio(q.true_positives, q.map_occupied);
  q.recall = ratio(q.gt_matched, q.gt_occupied);
  q.recall_observed = ratio(q.gt_matched, q.gt_occupied_observed);
  q.free_correct = ratio(q.free_matched, q.map_free);
  return q;
}

std::ostream& operator<<(std::ostream& os, const MapQuality& q) {
  return os << "precision " << q.precision << " (" << q.true_positives << "/" << q.map_occupied
            << "), recall " << q.recall << " (" << q.gt_matched << "/" << q.gt_occupied
            << "), observed recall " << q.recall_observed << " (" << q.gt_matched << "/"
            << q.gt_occupied_observed << "), free correct " << q.free_correct << " ("
            << q.free_matched << "/" << q.map_free << ")";
}

}  // namespace slam2d
