// SPDX-License-Identifier: MIT
// BagSource for MCAP files: one pass at open for the topics and the pose messages (tf, odometry),
// then one pass per scan stream.
#include <filesystem>
#include <map>
#include <optional>

#include "bag_source.h"
#include "cdr.h"
#include "mcap_reader.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

struct ChannelInfo {
  std::string topic, type, encoding;
};

class McapSource final : public BagSource {
 public:
  McapSource(std::string path, std::string file) : path_(std::move(path)), file_(std::move(file)) {
    McapReader reader(file_);
    std::map<std::string, TopicInfo> topics;
    McapRecord r;
    while (reader.Next(r)) {
      if (r.kind == McapRecord::Kind::kSchema) {
        schemas_[r.id] = ShortRos2Type(r.name);
      } else if (r.kind == McapRecord::Kind::kChannel) {
        const auto s = schemas_.find(r.schema_id);
        channels_[r.id] = {std::string(r.name), s == schemas_.end() ? "" : s->second,
                           std::string(r.encoding)};
      } else {
        const ChannelInfo& c = Channel(r);
        TopicInfo& t = topics[c.topic];
        const double time = static_cast<double>(r.log_time) * 1e-9;
        if (t.count == 0) t = {c.topic, c.type, 0, time, time};
        ++t.count;
        t.first_s = std::min(t.first_s, time);
        t.last_s = std::max(t.last_s, time);
        KeepPoses(c, r);
      }
    }
    for (auto& [name, info] : topics) topics_.push_back(info);
    // Topics with a channel but no message.
    for (const auto& [id, c] : channels_) {
      if (topics.count(c.topic) == 0) topics_.push_back({c.topic, c.type, 0, 0.0, 0.0});
    }
  }

  const std::string& path() const override { return path_; }
  const std::vector<TopicInfo>& topics() const override { return topics_; }

  void ReadPoses(const std::string& odom_topic, std::vector<TransformMessage>& tf,
                 std::vector<OdometryMessage>& odom) override {
    tf.insert(tf.end(), tf_.begin(), tf_.end());
    if (const auto it = odometry_.find(odom_topic); it != odometry_.end()) {
      odom.insert(odom.end(), it->second.begin(), it->second.end());
    }
  }

  void StartScans(const std::string& topic) override {
    scan_topic_ = topic;
    scans_.emplace(file_);
  }

  bool NextScan(ScanMessage& scan) override {
    if (!scans_) return false;
    McapRecord r;
    while (scans_->Next(r)) {
      if (r.kind != McapRecord::Kind::kMessage) continue;
      const ChannelInfo& c = Channel(r);
      if (c.topic != scan_topic_) continue;
      NeedCdr(c, r);
      scan = DecodeLaserScan(r.data, {path_, r.offset, c.topic});
      return true;
    }
    return false;
  }

 private:
  const ChannelInfo& Channel(const McapRecord& r) const {
    const auto it = channels_.find(r.id);
    if (it == channels_.end()) {
      throw Error(path_ + ": byte offset " + std::to_string(r.offset) + ": message on channel " +
                  std::to_string(r.id) + ", which no Channel record defines");
    }
    return it->second;
  }

  void NeedCdr(const ChannelInfo& c, const McapRecord& r) const {
    if (c.encoding != "cdr") {
      throw Error(path_ + ": byte offset " + std::to_string(r.offset) + ": topic " + c.topic +
                  " is encoded as '" + c.encoding + "'; slam2d reads ROS 2 CDR messages only");
    }
  }

  void KeepPoses(const ChannelInfo& c, const McapRecord& r) {
    if (c.type == kTfType && (c.topic == "/tf" || c.topic == "/tf_static")) {
      NeedCdr(c, r);
      DecodeTfMessage(r.data, {path_, r.offset, c.topic}, c.topic == "/tf_static", tf_);
    } else if (c.type == kOdometryType) {
      NeedCdr(c, r);
      odometry_[c.topic].push_back(DecodeOdometry(r.data, {path_, r.offset, c.topic}));
    }
  }

  std::string path_, file_;
  std::map<std::uint16_t, std::string> schemas_;
  std::map<std::uint16_t, ChannelInfo> channels_;
  std::vector<TopicInfo> topics_;
  std::vector<TransformMessage> tf_;
  std::map<std::string, std::vector<OdometryMessage>> odometry_;
  std::string scan_topic_;
  std::optional<McapReader> scans_;
};

}  // namespace

std::unique_ptr<BagSource> OpenMcapFile(const std::string& path, const std::string& file) {
  return std::make_unique<McapSource>(path, file);
}

std::unique_ptr<BagSource> OpenMcapBag(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return OpenRosbag2Folder(path);
  return OpenMcapFile(path, path);
}

}  // namespace slam2d::bag
