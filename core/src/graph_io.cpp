// SPDX-License-Identifier: MIT
#include "slam2d/core/graph_io.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string_view>
#include <unordered_set>
#include <utility>
#include <vector>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/line_reader.h"

namespace slam2d {

const char* ToString(GraphFormat format) {
  switch (format) {
    case GraphFormat::kAuto:
      return "auto";
    case GraphFormat::kG2o:
      return "g2o";
    case GraphFormat::kToro:
      return "toro";
    case GraphFormat::kIsam:
      return "isam";
  }
  return "unknown";
}

namespace {

// Node ids must fit comfortably in int64 and in our index arithmetic.
constexpr long long kMaxNodeId = (1LL << 53);

struct PendingEdge {
  Edge edge;
  std::size_t line;
};

GraphFormat DetectFormat(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  auto ends_with = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (ends_with(".g2o") || ends_with(".g2o.gz")) return GraphFormat::kG2o;
  if (ends_with(".graph") || ends_with(".graph.gz") || ends_with(".toro"))
    return GraphFormat::kToro;
  LineReader lines(path);
  std::string line;
  while (lines.Next(line)) {
    const auto f = SplitFields(line);
    if (f.empty() || f[0].front() == '#') continue;
    if (f[0] == "VERTEX_SE2" || f[0] == "EDGE_SE2" || f[0] == "FIX") return GraphFormat::kG2o;
    if (f[0] == "VERTEX2" || f[0] == "VERTEX" || f[0] == "EDGE") return GraphFormat::kToro;
    // TORO files list their vertices first; an EDGE2 file that starts with edges is iSAM's
    // (square-root information, no vertices).
    if (f[0] == "EDGE2" || f[0] == "ODOMETRY") return GraphFormat::kIsam;
    throw ParseError(path, lines.lineNumber(),
                     "cannot tell the graph format from record '" + std::string(f[0]) +
                         "' (expected g2o VERTEX_SE2/EDGE_SE2 or TORO VERTEX2/EDGE2)");
  }
  throw ParseError(path, 0, "empty graph file: no vertices or edges");
}

void CheckInformation(const Eigen::Matrix3d& info, const LineReader& lines) {
  Eigen::LDLT<Eigen::Matrix3d> ldlt(info);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      (ldlt.vectorD().array() <= 0.0).any()) {
    throw ParseError(lines.path(), lines.lineNumber(),
                     "information matrix is not positive definite");
  }
}

using Fields = std::vector<std::string_view>;

/// Throws unless the record has exactly n fields (its tag included).
void NeedFields(const Fields& f, std::size_t n, const LineReader& lines) {
  if (f.size() != n) {
    throw ParseError(lines.path(), lines.lineNumber(),
                     std::string(f[0]) + " needs " + std::to_string(n - 1) + " fields, found " +
                         std::to_string(f.size() - 1) +
                         (lines.lastLineUnterminated() ? " (truncated last line?)" : ""));
  }
}

NodeId ParseId(const Fields& f, std::size_t i, const LineReader& lines) {
  return NodeId(ParseInt(f[i], "node id", lines, 0, kMaxNodeId));
}

/// The information matrix from the six numbers of an edge record, in the format's order.
Eigen::Matrix3d InformationOf(const double m[6], GraphFormat format) {
  Eigen::Matrix3d I;
  if (format == GraphFormat::kG2o) {  // xx xy xt yy yt tt
    I << m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5];
  } else if (format == GraphFormat::kToro) {  // xx xy yy tt xt yt
    I << m[0], m[1], m[4], m[1], m[2], m[5], m[4], m[5], m[3];
  } else {  // iSAM: upper-triangular square root R (xx xy xt yy yt tt), Omega = R^T R
    Eigen::Matrix3d R;
    R << m[0], m[1], m[2], 0.0, m[3], m[4], 0.0, 0.0, m[5];
    I = R.transpose() * R;
  }
  return I;
}

/// An edge record: ids, measurement, information. Consecutive ids make an odometry edge.
Edge ParseEdge(const Fields& f, GraphFormat format, const LineReader& lines) {
  NeedFields(f, 12, lines);
  Edge e;
  e.from = ParseId(f, 1, lines);
  e.to = ParseId(f, 2, lines);
  if (e.from == e.to) {
    throw ParseError(lines.path(), lines.lineNumber(), "edge from a vertex to itself");
  }
  e.measurement = Pose2(ParseDouble(f[3], "dx", lines), ParseDouble(f[4], "dy", lines),
                        ParseDouble(f[5], "dtheta", lines));
  double m[6];
  for (int k = 0; k < 6; ++k) m[k] = ParseDouble(f[6 + k], "information entry", lines);
  e.information = InformationOf(m, format);
  CheckInformation(e.information, lines);
  const long long gap = e.to.value - e.from.value;
  e.kind = (gap == 1 || gap == -1) ? EdgeKind::kOdometry : EdgeKind::kLoopClosure;
  return e;
}

/// A vertex record, added to the graph.
void AddVertex(const Fields& f, const LineReader& lines, PoseGraph& graph) {
  NeedFields(f, 5, lines);
  const NodeId v = ParseId(f, 1, lines);
  const Pose2 pose(ParseDouble(f[2], "x", lines), ParseDouble(f[3], "y", lines),
                   ParseDouble(f[4], "theta", lines));
  if (graph.HasNode(v)) {
    throw ParseError(lines.path(), lines.lineNumber(),
                     "duplicate vertex " + std::to_string(v.value));
  }
  graph.AddNode(v, pose);
}

/// A file's records: its vertices already in `graph`; edges and fixes with their lines, added
/// once every vertex is known.
struct GraphRecords {
  PoseGraph graph;
  std::vector<PendingEdge> edges;
  std::vector<std::pair<NodeId, std::size_t>> fixes;
};

GraphRecords ReadRecords(const std::string& path, GraphFormat format) {
  GraphRecords records;
  LineReader lines(path);
  std::string line;
  const bool g2o = format == GraphFormat::kG2o;
  while (lines.Next(line)) {
    const Fields f = SplitFields(line);
    if (f.empty() || f[0].front() == '#') continue;
    const std::string_view tag = f[0];
    const bool is_vertex = g2o ? tag == "VERTEX_SE2" : (tag == "VERTEX2" || tag == "VERTEX");
    const bool is_edge = g2o ? tag == "EDGE_SE2"
                             : (tag == "EDGE2" || tag == "EDGE" ||
                                (tag == "ODOMETRY" && format == GraphFormat::kIsam));
    if (is_vertex && format != GraphFormat::kIsam) {
      AddVertex(f, lines, records.graph);
    } else if (is_edge) {
      records.edges.push_back({ParseEdge(f, format, lines), lines.lineNumber()});
    } else if (tag == "FIX" && g2o) {
      if (f.size() < 2) throw ParseError(path, lines.lineNumber(), "FIX needs a vertex id");
      for (std::size_t i = 1; i < f.size(); ++i)
        records.fixes.emplace_back(ParseId(f, i, lines), lines.lineNumber());
    } else {
      throw ParseError(
          path, lines.lineNumber(),
          "unknown record '" + std::string(tag) + "' for " + ToString(format) + " format");
    }
  }
  return records;
}

/// Edges only (SE-Sync's manhattan/kitti, iSAM): the vertices the edges name, at the
/// identity, in id order.
void AddVerticesOfEdges(const std::vector<PendingEdge>& edges, PoseGraph& graph) {
  std::vector<NodeId> ids;
  std::unordered_set<NodeId> seen;
  for (const auto& p : edges) {
    for (NodeId v : {p.edge.from, p.edge.to}) {
      if (seen.insert(v).second) ids.push_back(v);
    }
  }
  std::sort(ids.begin(), ids.end());
  for (NodeId v : ids) graph.AddNode(v, Pose2());
}

}  // namespace

GraphReadResult ReadGraph(const std::string& path, GraphFormat format) {
  if (format == GraphFormat::kAuto) format = DetectFormat(path);
  GraphRecords records = ReadRecords(path, format);
  GraphReadResult result;
  result.format = format;
  result.graph = std::move(records.graph);
  PoseGraph& graph = result.graph;
  if (graph.numNodes() == 0 && records.edges.empty()) {
    throw ParseError(path, 0, "empty graph file: no vertices or edges");
  }
  result.has_vertices = graph.numNodes() > 0;
  if (!result.has_vertices) AddVerticesOfEdges(records.edges, graph);
  graph.edges().reserve(records.edges.size());
  for (const auto& p : records.edges) {
    for (NodeId v : {p.edge.from, p.edge.to}) {
      if (!graph.HasNode(v)) {
        throw ParseError(path, p.line, "edge refers to missing vertex " + std::to_string(v.value));
      }
    }
    graph.AddEdge(p.edge);
  }
  for (const auto& [v, at] : records.fixes) {
    if (!graph.HasNode(v)) {
      throw ParseError(path, at, "FIX refers to missing vertex " + std::to_string(v.value));
    }
    graph.SetFixed(v);
  }
  return result;
}

void WriteG2o(const std::string& path, const PoseGraph& graph) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    char buf[512];
    for (const Node& n : graph.nodes()) {
      std::snprintf(buf, sizeof buf, "VERTEX_SE2 %lld %.17g %.17g %.17g\n",
                    static_cast<long long>(n.id.value), n.pose.x(), n.pose.y(), n.pose.theta());
      out << buf;
    }
    for (NodeId id : graph.fixed()) out << "FIX " << id.value << "\n";
    for (const Edge& e : graph.edges()) {
      const Eigen::Matrix3d& I = e.information;
      std::snprintf(buf, sizeof buf,
                    "EDGE_SE2 %lld %lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    static_cast<long long>(e.from.value), static_cast<long long>(e.to.value),
                    e.measurement.x(), e.measurement.y(), e.measurement.theta(), I(0, 0), I(0, 1),
                    I(0, 2), I(1, 1), I(1, 2), I(2, 2));
      out << buf;
    }
  });
}

void WriteToro(const std::string& path, const PoseGraph& graph) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    char buf[512];
    for (const Node& n : graph.nodes()) {
      std::snprintf(buf, sizeof buf, "VERTEX2 %lld %.17g %.17g %.17g\n",
                    static_cast<long long>(n.id.value), n.pose.x(), n.pose.y(), n.pose.theta());
      out << buf;
    }
    for (const Edge& e : graph.edges()) {
      const Eigen::Matrix3d& I = e.information;
      std::snprintf(buf, sizeof buf,
                    "EDGE2 %lld %lld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    static_cast<long long>(e.from.value), static_cast<long long>(e.to.value),
                    e.measurement.x(), e.measurement.y(), e.measurement.theta(), I(0, 0), I(0, 1),
                    I(1, 1), I(2, 2), I(0, 2), I(1, 2));
      out << buf;
    }
  });
}

}  // namespace slam2d
