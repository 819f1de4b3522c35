// SPDX-License-Identifier: MIT
// Localisation in a saved session's map: the map stays fixed, each scan is placed against it.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "slam2d/core/laser_scan.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/likelihood_grid.h"
#include "slam2d/frontend/preprocess.h"
#include "slam2d/pipeline/pipeline_config.h"
#include "slam2d/session/session.h"

namespace slam2d {

/// What happened to one scan.
enum class LocalizationState {
  kLocalized,     ///< placed by a good match against the map
  kPoor,          ///< poor match, placed by the motion prior (not counted as localised)
  kNotLocalized,  ///< no placement: before the global search found it, or lost
};
const char* ToString(LocalizationState state);

struct LocalizedScan {
  double timestamp = 0.0;
  LocalizationState state = LocalizationState::kNotLocalized;
  Pose2 T_map_robot;  ///< meaningful unless kNotLocalized
  double rmse = 0.0, inlier_ratio = 0.0;
};

/// A change of the localiser's state, for the report.
struct LocalizationEvent {
  enum class Kind { kInitialized, kLost, kRelocalized };
  Kind kind = Kind::kInitialized;
  double timestamp = 0.0;  ///< s, the scan it concerns
  Pose2 T_map_robot;       ///< where (the placement found, or the last one before being lost)
};
const char* ToString(LocalizationEvent::Kind kind);

/// A global placement of one scan (PlaceGlobally).
struct GlobalPlacement {
  bool found = false;
  bool ambiguous = false;
  std::string message;  ///< why not found
  Pose2 T_map_robot;
  double score = 0.0;
  IcpResult refined;  ///< ICP against the map from the correlative placement
};

/// Localisation in a fixed map (a Session's keyframes): each scan is matched by ICP against
/// the merged keyframe points (one KD-tree, one set of normals, both built once) from the
/// motion prior's prediction (odometry where both scans have it, else constant velocity, as
/// tracking predicts). Without an initial pose, and again once lost, the correlative matcher's
/// branch and bound (Hess et al. 2016) searches the whole map at every heading; an
/// unambiguous placement, refined by ICP, is taken once `confirm_scans` good matches in a row
/// follow it (the scans meanwhile are placed when it is confirmed).
class Localizer {
 public:
  /// Throws Error when the session has no keyframe points. `preprocess` makes each scan's
  /// points (as the mapping pipeline's does).
  explicit Localizer(const Session& session, LocalizerOptions options = {},
                     PreprocessOptions preprocess = PipelineConfig{}.preprocess);
  ~Localizer();
  Localizer(const Localizer&) = delete;
  Localizer& operator=(const Localizer&) = delete;

  /// Forgets every scan given: the next one starts a new log (the map, its KD-tree and grid
  /// are kept).
  void Restart();
  /// Starts tracking at T_map_robot with the next scan (no global search).
  void SetInitialPose(const Pose2& T_map_robot);
  /// Places the next scan of the log.
  void AddScan(const LaserScan& scan);

  /// One entry per scan given; entries of scans awaiting confirmation change when it comes.
  const std::vector<LocalizedScan>& scans() const;
  const std::vector<LocalizationEvent>& events() const;
  std::size_t global_searches() const;

  /// The global search alone, on one scan (does not change the localiser's state).
  GlobalPlacement PlaceGlobally(const LaserScan& scan) const;
  /// The same for points already preprocessed (robot frame), e.g. another session's keyframe.
  GlobalPlacement PlacePointsGlobally(const PointCloud2& points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace slam2d
