// SPDX-License-Identifier: MIT
#include "slam2d/bag/log_reader.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "bag_scan_reader.h"
#include "slam2d/core/error.h"

namespace slam2d {

std::string_view ToString(LogFormat format) {
  switch (format) {
    case LogFormat::kCarmen:
      return "carmen_log";
    case LogFormat::kRos1Bag:
      return "ros1_bag";
    case LogFormat::kMcap:
      return "mcap";
    case LogFormat::kSqlite:
      return "rosbag2_sqlite3";
  }
  return "unknown";
}

LogFormat DetectLogFormat(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (!std::filesystem::exists(std::filesystem::path(path) / "metadata.yaml", ec)) {
      throw Error(path + ": a folder without metadata.yaml is not a rosbag2 bag");
    }
    const bag::Rosbag2Storage storage = bag::ReadRosbag2Metadata(path);
    const LogFormat want = storage.identifier == "mcap" ? LogFormat::kMcap : LogFormat::kSqlite;
    for (const std::string& file : storage.files) {
      if (DetectLogFormat(file) != want) {
        throw Error(file + ": not " + (want == LogFormat::kMcap ? "an MCAP" : "an SQLite") +
                    " file, as metadata.yaml's storage_identifier " + storage.identifier +
                    " says");
      }
    }
    return want;
  }
  std::ifstream in(path, std::ios::binary);
  char head[16] = {};
  in.read(head, sizeof head);
  const auto got = static_cast<std::size_t>(in.gcount());
  auto starts = [&](const char* magic, std::size_t n) {
    return got >= n && std::memcmp(head, magic, n) == 0;
  };
  if (starts("#ROSBAG V2.0\n", 13)) return LogFormat::kRos1Bag;
  if (starts("#ROSBAG V", 9))
    throw Error(path + ": byte offset 9: only ROS 1 bag format 2.0 is supported");
  if (starts("\x89MCAP", 5)) return LogFormat::kMcap;  // the reader checks the rest
  if (starts("SQLite format 3", 16)) return LogFormat::kSqlite;
  return LogFormat::kCarmen;
}

LogReader::LogReader(const std::string& path, const LogReadOptions& options)
    : path_(path), format_(DetectLogFormat(path)) {
  switch (format_) {
    case LogFormat::kCarmen:
      carmen_ = std::make_unique<CarmenReader>(path, options.carmen);
      break;
    case LogFormat::kRos1Bag:
      bag_ = std::make_unique<bag::BagScanReader>(bag::OpenRos1Bag(path), options.bag);
      break;
    case LogFormat::kMcap:
      bag_ = std::make_unique<bag::BagScanReader>(bag::OpenMcapBag(path), options.bag);
      break;
    case LogFormat::kSqlite:
      bag_ = std::make_unique<bag::BagScanReader>(bag::OpenDb3Bag(path), options.bag);
      break;
  }
}

LogReader::~LogReader() = default;

std::optional<CarmenRecord> LogReader::Next() {
  if (carmen_) return carmen_->Next();
  if (std::optional<LaserScan> scan = bag_->Next()) return CarmenRecord(std::move(*scan));
  return std::nullopt;
}

std::size_t LogReader::scanMessages() const { return bag_ ? bag_->topicMessages() : 0; }

std::size_t LogReader::skippedScans() const {
  return bag_ ? bag_->skippedNoPose() + bag_->skippedBadSize() : 0;
}

std::vector<std::string> LogReader::warnings() const {
  return bag_ ? bag_->warnings() : std::vector<std::string>{};
}

std::string LogReader::formatName() const {
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(path_, ec);
  if (format_ == LogFormat::kMcap && folder) return "rosbag2_mcap";
  return std::string(ToString(format_));
}

std::string LogReader::compression() const {
  return format_ == LogFormat::kRos1Bag ? bag::Ros1BagCompression(path_) : std::string();
}

BagReadOptions LogReader::chosen() const {
  if (!bag_) return {};
  const bag::BagSelection& s = bag_->selection();
  return {s.scan_topic, s.odom_topic, s.odom_frame, s.base_frame};
}

std::string LogReader::description() const {
  if (!bag_) return {};
  const bag::BagSelection& s = bag_->selection();
  if (!s.has_odometry) return "scan topic " + s.scan_topic + ", no odometry (base " + s.base_frame + ")";
  return "scan topic " + s.scan_topic + ", odometry " +
         (s.odom_topic.empty() ? "from tf" : s.odom_topic) + " (" + s.odom_frame + " -> " +
         s.base_frame + ")";
}

}  // namespace slam2d
