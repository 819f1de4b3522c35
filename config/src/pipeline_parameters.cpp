// SPDX-License-Identifier: MIT
// The table of the pipeline's parameters (see pipeline_parameters.h): tracking's sections here,
// loop closure's and the back end's in loop_parameters.cpp, ICP's and the likelihood field's
// (shared by two sections each) in parameter_rows.h.
#include "slam2d/config/pipeline_parameters.h"

#include "parameter_rows.h"

namespace slam2d {
namespace {

constexpr ParameterSection kSections[] = {
    {"input",
     "Which topics and frames of a ROS bag make the scan stream (the --scan-topic, "
     "--odom-topic, --odom-frame and --base-frame options override them; a CARMEN log has none), "
     "and the thresholds of the input checks. The thresholds only decide what is reported as "
     "degraded (report.json, warnings); no estimate depends on them."},
    {"preprocess",
     "How each scan becomes points: range gating, then the voxel filter, then the "
     "isolated-point filter."},
    {"keyframes", "When a scan becomes a keyframe (a pose-graph node)."},
    {"local_map", "The map each scan is tracked against: the merged points of the last keyframes."},
    {"tracking_icp", "ICP of each scan against the local map, from odometry's guess."},
    {"tracking_recovery",
     "Re-search of a poor tracking match. A match that failed, or converged with an RMSE above "
     "max_rmse, is searched again by the correlative matcher over a window around odometry's "
     "guess against the local map; ICP from the best placement replaces it when that is a good "
     "match (RMSE at most max_rmse, no fewer inliers)."},
    {"tracking_polish", "A second, lighter point-to-line polish of a good tracking match."},
    {"dynamic_filter",
     "Points of a scan that the local map's keyframes saw through (something moved in there "
     "since) are left out of tracking and of the keyframe made from the scan. The scan is "
     "tracked first with all its points; when that match is good (RMSE at most "
     "tracking_recovery.max_rmse) its points are tested where it placed them, and if any moved "
     "the scan is tracked again from odometry's guess without them. The keyframe keeps them "
     "apart: the local map uses them, loop closure does not."},
    {"loop_icp", "ICP that verifies a loop-closure candidate against its submap."},
    {"odometry_noise",
     "Noise of the wheel odometry between two poses, used where ICP is degenerate or fails: "
     "sigma_xy = translation_noise * distance + translation_floor, sigma_theta = rotation_noise * "
     "|angle| + translation_rotation_noise * distance + rotation_floor."},
    {"motion_prior",
     "What predicts each scan's motion before it is matched. Without odometry the prediction "
     "is the previous scan's tracked motion (constant velocity per scan, as logs' stamps "
     "jitter), and the scan is matched from standing still as well, the better match kept "
     "(more inliers, or as many and a smaller RMSE): a start or a stop is not foreseen. The "
     "prediction's noise follows odometry_noise's model over the predicted increment and takes "
     "odometry noise's place in the match's fusion and in the keyframe chain's edges. In a "
     "corridor whose walls fix nothing along it, only odometry tells the motion along it: "
     "without odometry the map of such a corridor comes out too short or too long. "
     "report.json counts the scans predicted this way "
     "(tracking.scans_predicted_by_constant_velocity)."},
    {"match_noise",
     "Model error added to every scan-match covariance: ICP's Hessian covariance ignores "
     "correlated and systematic errors and is far too confident on its own."},
    {"loop_closure",
     "Loop-closure candidate search and verification, and the dense refinement after the online "
     "pass."},
    {"optimizer",
     "The back end's least squares. Each re-optimisation on a loop closure uses these; the final "
     "optimisation is Levenberg-Marquardt with final_iterations, tolerances 1e-9 and "
     "loop_closure.kernel on the loop closures."},
    {"map_consistency",
     "The check of the map against its own scans after the final optimisation; it only reads, "
     "and reports (report.json's map_consistency, a warning per region, map_consistency.png). "
     "Each keyframe's endpoints are tested against the range views of a few other keyframes "
     "far apart in time and near in space, one per traversal: an endpoint is contradicted when "
     "more of them see through it than hit it (dynamic_filter's test) while its own traversal "
     "hits it too. Contradictions are grouped into regions on a coarse grid; a region counts "
     "when many beams and keyframes on both sides support it and it runs along a structure: a "
     "wall drawn where another pass saw through, as a missed or wrong loop closure leaves it."},
    {"localization",
     "Localisation in a saved session's map (slam2d localize, and the start of run --resume): "
     "the map stays fixed, each scan is matched by ICP (localization_icp) against the "
     "session's keyframe points from the motion prior's prediction. Without an initial pose, "
     "and again once lost, the correlative matcher searches the whole map at every heading; "
     "an unambiguous placement is taken once the next scans confirm it. The scans are "
     "preprocessed as the preprocess section says."},
    {"localization_icp", "ICP of each scan against the saved map."},
};

using Bag = BagReadOptions;
using In = InputChecks;
using Pre = PreprocessOptions;
using Kf = KeyframeOptions;
using Lm = LocalMapOptions;
using Rec = TrackingRecoveryOptions;
using Dyn = DynamicFilterOptions;
using Pts = DynamicPointOptions;
constexpr auto kBag = &PipelineConfig::bag;
constexpr auto kIn = &PipelineConfig::input;
constexpr auto kPre = &PipelineConfig::preprocess;
constexpr auto kKf = &PipelineConfig::keyframes;
constexpr auto kLm = &PipelineConfig::local_map;
constexpr auto kRec = &PipelineConfig::tracking_recovery;
constexpr auto kDyn = &PipelineConfig::dynamic_filter;

void AddInputAndMapRows(ParameterRows& rows) {
  // clang-format off
  rows.insert(rows.end(), {
    {"input", "scan_topic", At<kBag, &Bag::scan_topic>, "",
     "ROS bag: the sensor_msgs/LaserScan topic (\"\": the only one)"},
    {"input", "odom_topic", At<kBag, &Bag::odom_topic>, "",
     "ROS bag: the nav_msgs/Odometry topic (\"\": the only one; none: odometry from tf)"},
    {"input", "odom_frame", At<kBag, &Bag::odom_frame>, "",
     "ROS bag: the odometry's fixed frame, e.g. odom (\"\": the odometry's frame_id, else the "
     "parent of the lowest moving tf edge above the laser's frame)"},
    {"input", "base_frame", At<kBag, &Bag::base_frame>, "",
     "ROS bag: the robot's frame, e.g. base_link (\"\": the odometry's child_frame_id, else "
     "the child of that tf edge)"},
    {"input", "max_time_gap", At<kIn, &In::max_time_gap>, "s",
     "a longer forward step between consecutive scans' stamps is reported as a time gap (the "
     "logger paused): the motion across it rests on odometry and one scan match", 0, 1e9},
    {"input", "min_return_fraction", At<kIn, &In::min_return_fraction>, "",
     "scans with returns on fewer than this fraction of their beams are reported as sparse "
     "(tracked, but on few points)", 0, 1},
    {"preprocess", "min_range", At<kPre, &Pre::min_range>, "m",
     "shorter readings (the robot's body, dust) are dropped", 0, 1e3},
    {"preprocess", "max_range", At<kPre, &Pre::max_range>, "m",
     "longer readings and 'no return' ones are dropped; in the map they clear free space but "
     "mark nothing", 0, 1e3},
    {"preprocess", "voxel_filter", At<kPre, &Pre::voxel_filter>, "",
     "which voxel filter evens out the point density: grid (each voxel's centroid, as "
     "pcl::VoxelGrid gives) or none"},
    {"preprocess", "voxel_size", At<kPre, &Pre::voxel_size>, "m",
     "edge of a square voxel; each voxel's points are replaced by their centroid (0 = no voxel "
     "filter)", 0, 10},
    {"preprocess", "isolated_min_neighbors", At<kPre, &Pre::isolated_min_neighbors>, "",
     "points with fewer other points within isolated_radius are dropped (0 = off)", 0, 1e3},
    {"preprocess", "isolated_radius", At<kPre, &Pre::isolated_radius>, "m",
     "neighbourhood of the isolated-point filter", 0, 10},
    {"keyframes", "min_translation", At<kKf, &Kf::min_translation>, "m",
     "a scan that moved this far since the last keyframe is a new keyframe", 0, 100},
    {"keyframes", "min_rotation", At<kKf, &Kf::min_rotation>, "rad",
     "so is a scan that turned this far since the last keyframe", 0, 7},
    {"local_map", "keyframes", At<kLm, &Lm::keyframes>, "",
     "how many recent keyframes form the local map", 1, 1000},
    {"local_map", "voxel_size", At<kLm, &Lm::voxel_size>, "m",
     "voxel filter of the merged local map (0 = off)", 0, 10},
  });
  // clang-format on
}

void AddTrackingRows(ParameterRows& rows) {
  // clang-format off
  rows.insert(rows.end(), {
    {"tracking_recovery", "enabled", At<kRec, &Rec::enabled>, "",
     "search a poor tracking match again with the correlative matcher"},
    {"tracking_recovery", "odometry_when_poor", At<kRec, &Rec::odometry_when_poor>, "",
     "a match still poor after that (or with the search off) whose correction of odometry's "
     "guess odometry's own noise cannot explain (chi2 above odometry_gate) is not used: the "
     "scan is placed by odometry, as where ICP fails; a poor match odometry can explain is "
     "still fused"},
    {"tracking_recovery", "odometry_gate", At<kRec, &Rec::odometry_gate>, "chi2",
     "that contradiction's Mahalanobis^2 against odometry's covariance (3 dof; 16.27 = "
     "99.9 %)", 0, 1e9},
    {"tracking_recovery", "max_rmse", At<kRec, &Rec::max_rmse>, "m",
     "a tracking match with a larger ICP RMSE (or a failed one) is poor", 0, 10},
    {"tracking_recovery", "linear_window", At<kRec, &Rec::linear_window>, "m",
     "half width of the search in x and y around odometry's guess", 0, 100},
    {"tracking_recovery", "angular_window", At<kRec, &Rec::angular_window>, "rad",
     "half width of the search in heading", 0, 3.2},
    {"tracking_recovery", "map_radius", At<kRec, &Rec::map_radius>, "m",
     "the local-map points within this of the newest keyframe are searched", 0.5, 1e3},
  });
  // clang-format on
  AddGridRows<kRec, &Rec::grid>(rows, "tracking_recovery");
  // clang-format off
  rows.insert(rows.end(), {
    {"tracking_polish", "good_match_point_to_point_weight",
     At<&PipelineConfig::tracking_polish, &TrackingPolishOptions::good_match_point_to_point_weight>,
     "", "point-to-point weight of a second point-to-line polish of a tracking match whose RMSE "
     "is at most tracking_recovery.max_rmse (the first keeps tracking_icp's). A lighter weight "
     "keeps less of point-to-point's pull towards the local map's samples, which along a wall "
     "seen at a grazing angle lie up to a sample spacing behind the true correspondence "
     "(negative = no second polish)", -1, 100},
    {"dynamic_filter", "enabled", At<kDyn, &Dyn::enabled>, "",
     "leave the points the local map's keyframes saw through out of tracking and loop closure"},
    {"dynamic_filter", "margin", At<kDyn, &Dyn::points, &Pts::margin>, "m",
     "both beams beside a point must end this much beyond it to see through it", 0, 100},
    {"dynamic_filter", "min_through", At<kDyn, &Dyn::points, &Pts::min_through>, "",
     "keyframes that must see through a point (and more than hit it) for it to be left out",
     1, 1000},
  });
  // clang-format on
}

/// The noise model at `Path` (an OdometryNoise), as section `section`.
template <auto... Path>
void AddOdometryNoiseRows(ParameterRows& rows, std::string_view section) {
  using On = OdometryNoise;
  // clang-format off
  rows.insert(rows.end(), {
    {section, "translation_noise", At<Path..., &On::translation_noise>, "m/m",
     "position std per metre travelled", 0, 10},
    {section, "rotation_noise", At<Path..., &On::rotation_noise>, "rad/rad",
     "heading std per radian turned", 0, 10},
    {section, "translation_rotation_noise", At<Path..., &On::translation_rotation_noise>,
     "rad/m", "heading std per metre travelled", 0, 10},
    {section, "translation_floor", At<Path..., &On::translation_floor>, "m",
     "position std added to every increment", 1e-6, 10},
    {section, "rotation_floor", At<Path..., &On::rotation_floor>, "rad",
     "heading std added to every increment", 1e-6, 10},
  });
  // clang-format on
}

void AddNoiseRows(ParameterRows& rows) {
  using Mp = MotionPriorOptions;
  using Mn = MatchNoiseFloor;
  constexpr auto kMp = &PipelineConfig::motion_prior;
  constexpr auto kMn = &PipelineConfig::match_noise;
  AddOdometryNoiseRows<&PipelineConfig::odometry_noise>(rows, "odometry_noise");
  rows.push_back({"motion_prior", "source", At<kMp, &Mp::source>, "",
                  "auto: each scan's motion predicted by the log's odometry where it has it, "
                  "else by constant velocity (a log without odometry, as many ROS bags are); "
                  "odometry: always by the log's odometry; constant_velocity: always by the "
                  "previous tracked motion (a log whose odometry is missing or wrong)"});
  AddOdometryNoiseRows<kMp, &Mp::constant_velocity_noise>(rows, "motion_prior");
  // clang-format off
  rows.insert(rows.end(), {
    {"match_noise", "translation", At<kMn, &Mn::translation>, "m",
     "position std added to every scan match", 0, 10},
    {"match_noise", "rotation", At<kMn, &Mn::rotation>, "rad",
     "heading std added to every scan match", 0, 10},
  });
  // clang-format on
}

ParameterRows MakeRows() {
  ParameterRows rows;
  AddInputAndMapRows(rows);
  AddIcpRows<&PipelineConfig::tracking_icp>(rows, "tracking_icp");
  AddTrackingRows(rows);
  AddIcpRows<&PipelineConfig::loop_icp>(rows, "loop_icp");
  AddNoiseRows(rows);
  AddLoopClosureRows(rows);
  AddOptimizerRows(rows);
  AddMapConsistencyRows(rows);
  AddLocalizationRows(rows);
  return rows;
}

}  // namespace

std::span<const Parameter> PipelineParameters() {
  static const ParameterRows rows = MakeRows();
  return rows;
}

std::span<const ParameterSection> PipelineParameterSections() { return kSections; }

}  // namespace slam2d
