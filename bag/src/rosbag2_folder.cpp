// SPDX-License-Identifier: MIT
// A rosbag2 folder: metadata.yaml names the storage format and the file(s).
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "bag_source.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {

std::string Rosbag2StorageFile(const std::string& folder) {
  const std::filesystem::path meta = std::filesystem::path(folder) / "metadata.yaml";
  const std::string m = meta.string();
  YAML::Node info;
  try {
    info = YAML::LoadFile(m)["rosbag2_bagfile_information"];
  } catch (const YAML::Exception& e) {
    throw Error(m + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!info || !info.IsMap()) throw Error(m + ": no rosbag2_bagfile_information section");
  std::vector<std::string> files;
  try {
    if (const YAML::Node f = info["relative_file_paths"]; f && f.IsSequence()) {
      for (const YAML::Node& n : f) files.push_back(n.as<std::string>());
    }
  } catch (const YAML::Exception& e) {
    throw Error(m + ":" + std::to_string(e.mark.line + 1) + ": relative_file_paths: " + e.msg);
  }
  if (files.empty()) throw Error(m + ": relative_file_paths names no storage file");
  if (files.size() > 1) {
    throw Error(m + ": the bag is split into " + std::to_string(files.size()) +
                " files; slam2d reads one (merge them with `ros2 bag convert`)");
  }
  std::filesystem::path file = std::filesystem::path(folder) / files.front();
  if (!std::filesystem::exists(file))
    throw Error(m + ": storage file " + file.string() + " does not exist");
  return file.string();
}

}  // namespace slam2d::bag
