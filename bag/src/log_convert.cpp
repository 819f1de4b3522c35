// SPDX-License-Identifier: MIT
#include "slam2d/bag/log_convert.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <variant>

#include "log_sink.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, std::string_view tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The output is built under a temporary name beside it and renamed into place by Commit();
/// until then (an error), the temporary is removed.
class TempOutput {
 public:
  TempOutput(std::string out, bool folder) : out_(std::move(out)), folder_(folder) {
    while (out_.size() > 1 && out_.back() == '/') out_.pop_back();
    tmp_ = out_ + ".tmp." + std::to_string(::getpid());
    fs::path parent = fs::path(out_).parent_path();
    if (parent.empty()) parent = ".";
    std::error_code ec;
    if (!fs::is_directory(parent, ec)) {
      throw Error("cannot write " + out_ + ": no folder " + parent.string());
    }
    if (::access(parent.c_str(), W_OK) != 0) {
      throw Error("cannot write " + out_ + ": " + parent.string() + ": " + std::strerror(errno));
    }
    fs::remove_all(tmp_, ec);
    if (folder_ && !fs::create_directory(tmp_, ec)) {
      throw Error("cannot write " + out_ + ": cannot create " + tmp_ + ": " + ec.message());
    }
  }
  ~TempOutput() {
    std::error_code ec;
    if (!committed_) fs::remove_all(tmp_, ec);
  }
  const std::string& path() const { return tmp_; }
  const std::string& out() const { return out_; }
  void Commit() {
    std::error_code ec;
    if (folder_ && fs::is_directory(out_, ec) && fs::is_empty(out_, ec)) fs::remove(out_, ec);
    fs::rename(tmp_, out_, ec);
    if (ec) throw Error("cannot write " + out_ + ": rename failed: " + ec.message());
    committed_ = true;
  }

 private:
  std::string out_, tmp_;
  bool folder_;
  bool committed_ = false;
};

std::uint64_t Nanos(bag::RosTime t) {
  return static_cast<std::uint64_t>(t.sec) * 1000000000ull + t.nsec;
}

/// rosbag2's metadata.yaml (version 5) for one MCAP file.
void WriteRosbag2Metadata(const std::string& folder, const std::string& file,
                          const bag::BagCounts& counts, const std::string& name) {
  static const std::map<std::string, std::string> kTypes = {
      {bag::kScanTopic, "sensor_msgs/msg/LaserScan"},
      {bag::kOdomTopic, "nav_msgs/msg/Odometry"},
      {bag::kTfTopic, "tf2_msgs/msg/TFMessage"},
      {bag::kTfStaticTopic, "tf2_msgs/msg/TFMessage"}};
  std::size_t total = 0;
  std::string topics;
  for (const auto& [topic, n] : counts.messages) {
    total += n;
    topics += "    - topic_metadata:\n        name: " + topic +
              "\n        type: " + kTypes.at(topic) + "\n        serialization_format: cdr\n" +
              "        offered_qos_profiles: \"\"\n      message_count: " + std::to_string(n) +
              "\n";
  }
  std::ofstream out(folder + "/metadata.yaml", std::ios::binary | std::ios::trunc);
  out << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n"
      << "  relative_file_paths:\n    - " << file
      << "\n  duration:\n    nanoseconds: " << Nanos(counts.last) - Nanos(counts.first)
      << "\n  starting_time:\n"
      << "    nanoseconds_since_epoch: " << Nanos(counts.first) << "\n  message_count: " << total
      << "\n  topics_with_message_count:\n"
      << topics << "  compression_format: \"\"\n  compression_mode: \"\"\n";
  out.flush();
  if (!out) throw Error("cannot write " + name + ": metadata.yaml: write failed");
}

std::unique_ptr<bag::RecordSink> MakeSink(ConvertFormat format, const TempOutput& tmp,
                                          const std::string& in, const ConvertOptions& options,
                                          bag::BagCounts& counts, std::string& mcap_name) {
  const std::string& c = options.compression;
  switch (format) {
    case ConvertFormat::kRos1Bag:
      return bag::MakeBagSink(bag::CreateRos1BagWriter(tmp.path(), tmp.out(), c), tmp.out(),
                              &counts);
    case ConvertFormat::kMcap:
      return bag::MakeBagSink(bag::CreateMcapBagWriter(tmp.path(), tmp.out(), c), tmp.out(),
                              &counts);
    case ConvertFormat::kRosbag2:
      mcap_name = fs::path(tmp.out()).filename().string() + "_0.mcap";
      return bag::MakeBagSink(bag::CreateMcapBagWriter(tmp.path() + "/" + mcap_name, tmp.out(), c),
                              tmp.out(), &counts);
    case ConvertFormat::kCarmen:
      if (!c.empty() && c != "none")
        throw Error(tmp.out() + ": a CARMEN log has no compression option (name it .gz)");
      return bag::MakeCarmenSink(tmp.path(), tmp.out(), EndsWith(tmp.out(), ".gz"), in);
  }
  throw Error("unknown output format");
}

void Note(ConvertStats& stats, std::map<std::string, std::size_t>& left, const std::string& what) {
  ++stats.left_out;
  ++left[what];
}

}  // namespace

std::string_view ToString(ConvertFormat format) {
  switch (format) {
    case ConvertFormat::kRos1Bag:
      return "ros1_bag";
    case ConvertFormat::kMcap:
      return "mcap";
    case ConvertFormat::kRosbag2:
      return "rosbag2";
    case ConvertFormat::kCarmen:
      return "carmen";
  }
  return "unknown";
}

ConvertFormat OutputFormatFor(const std::string& out, bool rosbag2) {
  if (rosbag2 || EndsWith(out, "/")) return ConvertFormat::kRosbag2;
  if (EndsWith(out, ".bag")) return ConvertFormat::kRos1Bag;
  if (EndsWith(out, ".mcap")) return ConvertFormat::kMcap;
  for (const char* ext : {".clf", ".log", ".clf.gz", ".log.gz"}) {
    if (EndsWith(out, ext)) return ConvertFormat::kCarmen;
  }
  throw Error(out + ": unknown output format: name it .bag (ROS 1), .mcap, .clf, .log, .clf.gz " +
              "or .log.gz (CARMEN), or end it with / (or pass --rosbag2) for a rosbag2 folder");
}

ConvertStats ConvertLog(const std::string& in, const LogReadOptions& read, const std::string& out,
                        const ConvertOptions& options) {
  ConvertStats stats;
  stats.format = OutputFormatFor(out, options.rosbag2);
  if (std::error_code e; fs::equivalent(in, out, e)) throw Error(out + ": is the input itself");
  LogReader reader(in, read);
  const bool folder = stats.format == ConvertFormat::kRosbag2;
  TempOutput tmp(out, folder);
  stats.output = tmp.out();
  std::error_code ec;
  if (folder && fs::exists(tmp.out(), ec) &&
      !(fs::is_directory(tmp.out(), ec) && fs::is_empty(tmp.out(), ec))) {
    throw Error(tmp.out() + ": exists and is not an empty folder: remove it or name another");
  }
  bag::BagCounts counts;
  std::string mcap_name;
  std::unique_ptr<bag::RecordSink> sink =
      MakeSink(stats.format, tmp, in, options, counts, mcap_name);
  std::map<std::string, std::size_t> left;
  while (std::optional<CarmenRecord> r = reader.Next()) {
    if (const auto* s = std::get_if<LaserScan>(&*r)) {
      if (sink->Scan(*s)) {
        ++stats.scans;
      } else {
        Note(stats, left, s->sensor + " scans (a bag holds the first laser's)");
      }
    } else if (const auto* o = std::get_if<OdometryRecord>(&*r)) {
      if (sink->Odometry(*o))
        ++stats.odometry;
      else
        Note(stats, left, "ODOM records (the bag's odometry is each scan's)");
    } else if (const auto* p = std::get_if<ParamRecord>(&*r)) {
      if (sink->Param(*p))
        ++stats.params;
      else
        Note(stats, left, "PARAM records");
    } else {
      Note(stats, left, "TRUEPOS records");
    }
  }
  if (stats.scans == 0) throw Error(in + ": no laser scans to convert");
  sink->Close();
  if (folder) WriteRosbag2Metadata(tmp.path(), mcap_name, counts, tmp.out());
  tmp.Commit();
  for (const auto& [what, n] : left)
    stats.notes.push_back(std::to_string(n) + " " + what + " left out");
  if (reader.skippedScans() != 0) {
    stats.notes.push_back(std::to_string(reader.skippedScans()) + " scans of " + in +
                          " skipped by its reader:");
    for (const std::string& w : reader.warnings()) stats.notes.push_back("  " + w);
  }
  return stats;
}

}  // namespace slam2d
