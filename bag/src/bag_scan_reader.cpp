// SPDX-License-Identifier: MIT
#include "bag_scan_reader.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "float_angle.h"
#include "slam2d/core/error.h"

namespace slam2d::bag {
namespace {

std::string TopicsOfType(const BagSource& source, const std::string& type) {
  std::string out;
  for (const TopicInfo& t : source.topics()) {
    if (t.type == type) out += (out.empty() ? "" : ", ") + t.topic;
  }
  return out;
}

/// The named topic (checked to exist with `type`), else the only topic of `type`; empty when
/// there is none and `required` is false.
std::string PickTopic(const BagSource& source, const std::string& named, const std::string& type,
                      const char* option, bool required) {
  if (!named.empty()) {
    for (const TopicInfo& t : source.topics()) {
      if (t.topic != named) continue;
      if (t.type != type) {
        throw Error(source.path() + ": topic " + named + " holds " + t.type + ", not " + type);
      }
      return named;
    }
    throw Error(source.path() + ": no topic " + named + " (" + type + " topics: " +
                (TopicsOfType(source, type).empty() ? "none" : TopicsOfType(source, type)) + ")");
  }
  std::vector<std::string> found;
  for (const TopicInfo& t : source.topics()) {
    if (t.type == type) found.push_back(t.topic);
  }
  if (found.size() == 1) return found.front();
  if (found.size() > 1) {
    throw Error(source.path() + ": several " + type + " topics (" + TopicsOfType(source, type) +
                "): choose one with " + option);
  }
  if (required) throw Error(source.path() + ": no " + type + " topic in the bag");
  return {};
}

std::string Stamp(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", t);
  return buf;
}

}  // namespace

BagSelection SelectTopics(const BagSource& source, const BagReadOptions& options) {
  BagSelection s;
  s.scan_topic = PickTopic(source, options.scan_topic, kLaserScanType, "--scan-topic", true);
  s.odom_topic = PickTopic(source, options.odom_topic, kOdometryType, "--odom-topic", false);
  s.odom_frame = options.odom_frame;
  s.base_frame = options.base_frame;
  return s;
}

BagScanReader::BagScanReader(std::unique_ptr<BagSource> source, const BagReadOptions& options)
    : source_(std::move(source)),
      selection_(SelectTopics(*source_, options)),
      tf_(source_->path()) {
  std::vector<TransformMessage> transforms;
  std::vector<OdometryMessage> odometry;
  source_->ReadPoses(selection_.odom_topic, transforms, odometry);
  for (const TransformMessage& m : transforms) tf_.Add(m);
  for (const OdometryMessage& m : odometry) tf_.AddOdometry(m);
  tf_.Finish();
  if (!odometry.empty()) {
    if (selection_.odom_frame.empty()) selection_.odom_frame = odometry.front().frame_id;
    if (selection_.base_frame.empty()) selection_.base_frame = odometry.front().child_frame_id;
  }
  source_->StartScans(selection_.scan_topic);
  // The first scan names the laser frame, from which the odometry frames are found.
  pending_ = source_->NextScan(message_);
  if (pending_) ResolveFrames(message_);
}

void BagScanReader::ResolveFrames(const ScanMessage& first) {
  if (!selection_.odom_frame.empty() && !selection_.base_frame.empty()) return;
  // Without odometry messages: the lowest moving edge above the laser is the odometry.
  const std::vector<std::string> chain = tf_.ChainToRoot(first.frame_id);
  for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
    if (!tf_.IsMoving(chain[i])) continue;
    if (selection_.base_frame.empty()) selection_.base_frame = chain[i];
    if (selection_.odom_frame.empty()) selection_.odom_frame = chain[i + 1];
    return;
  }
  if (!selection_.odom_frame.empty() || !selection_.base_frame.empty()) {
    throw Error(source_->path() + ": no odometry for the scans on " + selection_.scan_topic +
                ": no moving tf frame above '" + first.frame_id +
                "' (name both --odom-frame and --base-frame, or --odom-topic)");
  }
  // No odometry at all (many bags have none): the scans come without it, placed on the root
  // of their laser's static tf chain (the robot's base), and the pipeline predicts their
  // motion by constant velocity.
  selection_.has_odometry = false;
  selection_.base_frame = chain.back();
}

std::size_t BagScanReader::topicMessages() const {
  for (const TopicInfo& t : source_->topics()) {
    if (t.topic == selection_.scan_topic) return t.count;
  }
  return 0;
}

void BagScanReader::Warn(const ScanMessage& scan, const std::string& why) {
  if (warnings_.size() >= 5) return;
  warnings_.push_back(source_->path() + ": " + selection_.scan_topic + " scan at " +
                      Stamp(ToSeconds(scan.stamp)) + " s: " + why);
}

std::optional<LaserScan> BagScanReader::Next() {
  while (pending_ || source_->NextScan(message_)) {
    pending_ = false;
    ++scan_messages_;
    const ScanMessage& m = message_;
    const double t = ToSeconds(m.stamp);
    // ROS' angle count: angle_max is the last beam's bearing; one beam either way is common.
    const double span = (static_cast<double>(m.angle_max) - m.angle_min) / m.angle_increment;
    if (!std::isfinite(span) || std::abs(span + 1.0 - static_cast<double>(m.ranges.size())) > 1.5) {
      ++skipped_bad_size_;
      Warn(m, std::to_string(m.ranges.size()) + " ranges for " +
                  (std::isfinite(span) ? std::to_string(std::lround(span) + 1) : "no") +
                  " angles (angle_min, angle_max, angle_increment); skipped");
      continue;
    }
    const std::optional<Pose2> T_odom_base =
        selection_.has_odometry ? tf_.Lookup(selection_.odom_frame, selection_.base_frame, t)
                                : std::optional<Pose2>(Pose2());
    const std::optional<Pose2> T_base_laser = tf_.Lookup(selection_.base_frame, m.frame_id, t);
    if (!T_odom_base || !T_base_laser) {
      ++skipped_no_pose_;
      Warn(m, !T_odom_base ? "no odometry (" + selection_.odom_frame + " -> " +
                                 selection_.base_frame + ") at its stamp; skipped"
                           : "no tf from " + selection_.base_frame + " to its frame '" +
                                 m.frame_id + "'; skipped");
      continue;
    }
    LaserScan scan;
    scan.timestamp = t;
    scan.logger_timestamp = t;
    scan.angle_min = RecoverAngle(m.angle_min);
    scan.angle_increment = RecoverAngle(m.angle_increment);
    scan.max_range = m.range_max > 0.0f ? RecoverDecimal(m.range_max) : 0.0;
    scan.ranges = std::move(message_.ranges);
    // Below range_min is not a reading (REP 117); NaN and inf already mean "no return".
    for (float& r : scan.ranges) {
      if (r < m.range_min) r = std::numeric_limits<float>::quiet_NaN();
    }
    scan.pose = *T_odom_base;
    scan.odometry = *T_odom_base;
    scan.has_odometry = selection_.has_odometry;
    scan.sensor_offset = *T_base_laser;
    scan.sensor = selection_.scan_topic;
    return scan;
  }
  return std::nullopt;
}

}  // namespace slam2d::bag
