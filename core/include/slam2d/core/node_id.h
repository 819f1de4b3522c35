// SPDX-License-Identifier: MIT
// Strong id type for pose-graph nodes.
#pragma once

#include <compare>
#include <cstdint>
#include <functional>
#include <iosfwd>

namespace slam2d {

/// The id of a pose-graph node, as written in g2o/TORO files.
struct NodeId {
  std::int64_t value = -1;
  constexpr NodeId() = default;
  constexpr explicit NodeId(std::int64_t v) : value(v) {}
  constexpr auto operator<=>(const NodeId&) const = default;
};

std::ostream& operator<<(std::ostream& os, NodeId id);

}  // namespace slam2d

template <>
struct std::hash<slam2d::NodeId> {
  std::size_t operator()(slam2d::NodeId id) const noexcept {
    return std::hash<std::int64_t>{}(id.value);
  }
};
