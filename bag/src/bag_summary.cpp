// SPDX-License-Identifier: MIT
#include "slam2d/bag/bag_summary.h"

#include <functional>
#include <map>
#include <set>

#include "bag_source.h"
#include "slam2d/core/error.h"
#include "tf_tree.h"

namespace slam2d {
namespace {

std::unique_ptr<bag::BagSource> OpenBag(const std::string& path, LogFormat format) {
  if (format == LogFormat::kRos1Bag) return bag::OpenRos1Bag(path);
  if (format == LogFormat::kMcap) return bag::OpenMcapBag(path);
  if (format == LogFormat::kSqlite) return bag::OpenDb3Bag(path);
  throw Error(path + ": not a bag slam2d reads (" + std::string(ToString(format)) + ")");
}

}  // namespace

BagSummary SummarizeBag(const std::string& path) {
  BagSummary summary;
  summary.format = DetectLogFormat(path);
  const std::unique_ptr<bag::BagSource> source = OpenBag(path, summary.format);
  std::vector<bag::TransformMessage> tf;
  std::vector<bag::OdometryMessage> odometry;
  source->ReadPoses("", tf, odometry);
  bag::TfTree tree(path);
  for (const bag::TransformMessage& m : tf) tree.Add(m);
  for (const auto& e : tree.Edges())
    summary.tf_edges.push_back({e.parent, e.child, e.moving, e.samples});
  summary.tf_conflicts = tree.conflicts();
  for (const bag::TopicInfo& t : source->topics()) {
    BagTopicSummary s{t.topic, t.type, t.count, t.first_s, t.last_s, 0.0, ""};
    if (t.count >= 2 && t.last_s > t.first_s)
      s.rate_hz = static_cast<double>(t.count - 1) / (t.last_s - t.first_s);
    if (t.type == bag::kLaserScanType && t.count != 0) {
      bag::ScanMessage scan;
      source->StartScans(t.topic);
      if (source->NextScan(scan)) s.frame = scan.frame_id;
    } else if (t.type == bag::kOdometryType && t.count != 0) {
      std::vector<bag::TransformMessage> ignored;
      std::vector<bag::OdometryMessage> odom;
      source->ReadPoses(t.topic, ignored, odom);
      if (!odom.empty()) s.frame = odom.front().frame_id + " -> " + odom.front().child_frame_id;
    }
    summary.topics.push_back(s);
  }
  return summary;
}

std::string FormatTfTree(const std::vector<BagTfEdge>& edges) {
  std::map<std::string, std::vector<const BagTfEdge*>> children;
  std::set<std::string> childs;
  for (const BagTfEdge& e : edges) {
    children[e.parent].push_back(&e);
    childs.insert(e.child);
  }
  std::string out;
  std::set<std::string> printed;
  std::function<void(const std::string&, int)> print = [&](const std::string& frame, int depth) {
    if (!printed.insert(frame).second) return;  // a loop: each frame once
    for (const BagTfEdge* e : children[frame]) {
      out += std::string(2 * static_cast<std::size_t>(depth + 1), ' ') + e->child + " (" +
             (e->moving ? "moving, " + std::to_string(e->samples) + " transforms" : "static") +
             ")\n";
      print(e->child, depth + 1);
    }
  };
  for (const auto& [parent, list] : children) {
    if (childs.count(parent) != 0) continue;  // not a root
    out += parent + "\n";
    print(parent, 0);
  }
  return out;
}

}  // namespace slam2d
