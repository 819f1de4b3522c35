// SPDX-License-Identifier: MIT
// A rosbag2 folder: metadata.yaml names the storage format and the file(s); a split bag's
// files are read one after the other as one bag.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "bag_source.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

std::string Scalar(const YAML::Node& info, const char* key) {
  const YAML::Node n = info[key];
  return n && n.IsScalar() ? n.as<std::string>() : std::string();
}

class JoinedSource final : public BagSource {
 public:
  JoinedSource(std::string path, std::vector<std::unique_ptr<BagSource>> parts)
      : path_(std::move(path)), parts_(std::move(parts)) {
    std::map<std::string, std::size_t> index;
    for (const auto& part : parts_) {
      for (const TopicInfo& t : part->topics()) {
        const auto [it, added] = index.emplace(t.topic, topics_.size());
        if (added) {
          topics_.push_back(t);
          continue;
        }
        TopicInfo& all = topics_[it->second];
        if (t.count == 0) continue;
        all.first_s = all.count == 0 ? t.first_s : std::min(all.first_s, t.first_s);
        all.last_s = all.count == 0 ? t.last_s : std::max(all.last_s, t.last_s);
        all.count += t.count;
      }
    }
  }

  const std::string& path() const override { return path_; }
  const std::vector<TopicInfo>& topics() const override { return topics_; }

  void ReadPoses(const std::string& odom_topic, std::vector<TransformMessage>& tf,
                 std::vector<OdometryMessage>& odom) override {
    for (const auto& part : parts_) part->ReadPoses(odom_topic, tf, odom);
  }

  void StartScans(const std::string& topic) override {
    topic_ = topic;
    current_ = 0;
    parts_.front()->StartScans(topic_);
  }

  bool NextScan(ScanMessage& scan) override {
    while (current_ < parts_.size()) {
      if (parts_[current_]->NextScan(scan)) return true;
      if (++current_ < parts_.size()) parts_[current_]->StartScans(topic_);
    }
    return false;
  }

 private:
  std::string path_;
  std::vector<std::unique_ptr<BagSource>> parts_;
  std::vector<TopicInfo> topics_;
  std::string topic_;
  std::size_t current_ = 0;
};

}  // namespace

Rosbag2Storage ReadRosbag2Metadata(const std::string& folder) {
  const std::filesystem::path meta = std::filesystem::path(folder) / "metadata.yaml";
  const std::string m = meta.string();
  YAML::Node info;
  Rosbag2Storage storage;
  try {
    info = YAML::LoadFile(m)["rosbag2_bagfile_information"];
    if (!info || !info.IsMap()) throw Error(m + ": no rosbag2_bagfile_information section");
    storage.identifier = Scalar(info, "storage_identifier");
    if (const std::string c = Scalar(info, "compression_format"); !c.empty()) {
      throw Error(m + ": the bag is compressed (compression_format " + c + ", mode " +
                  Scalar(info, "compression_mode") +
                  "); slam2d reads uncompressed rosbag2 storage (`ros2 bag convert` writes it)");
    }
    if (const YAML::Node f = info["relative_file_paths"]; f && f.IsSequence()) {
      for (const YAML::Node& n : f) {
        storage.files.push_back((std::filesystem::path(folder) / n.as<std::string>()).string());
      }
    }
  } catch (const YAML::Exception& e) {
    throw Error(m + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (storage.identifier != "mcap" && storage.identifier != "sqlite3") {
    throw Error(m + ": storage_identifier '" + storage.identifier +
                "' is neither mcap nor sqlite3, the storage slam2d reads");
  }
  if (storage.files.empty()) throw Error(m + ": relative_file_paths names no storage file");
  for (const std::string& file : storage.files) {
    if (!std::filesystem::exists(file))
      throw Error(m + ": storage file " + file + " does not exist");
  }
  return storage;
}

std::unique_ptr<BagSource> OpenRosbag2Folder(const std::string& folder) {
  const Rosbag2Storage storage = ReadRosbag2Metadata(folder);
  std::vector<std::unique_ptr<BagSource>> parts;
  for (const std::string& file : storage.files) {
    parts.push_back(storage.identifier == "mcap" ? OpenMcapFile(folder, file)
                                                 : OpenDb3File(folder, file));
  }
  if (parts.size() == 1) return std::move(parts.front());
  return JoinBagSources(folder, std::move(parts));
}

std::unique_ptr<BagSource> JoinBagSources(std::string path,
                                          std::vector<std::unique_ptr<BagSource>> parts) {
  if (parts.empty()) throw Error(path + ": a bag of no storage file");
  return std::make_unique<JoinedSource>(std::move(path), std::move(parts));
}

std::unique_ptr<BagSource> OpenDb3Bag(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return OpenRosbag2Folder(path);
  return OpenDb3File(path, path);
}

}  // namespace slam2d::bag
