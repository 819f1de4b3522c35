// SPDX-License-Identifier: MIT
// Every parameter of the SLAM pipeline, with its default. The YAML reader lives in tools/.
#pragma once

#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/robust_kernel.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"

namespace slam2d {

/// Thresholds of the input checks. They only decide what is reported as degraded
/// (PipelineStats, warnings); no estimate depends on them.
struct InputChecks {
  /// s; a longer forward step between consecutive scans' stamps is reported as a time gap
  /// (the logger paused): the motion across it rests on odometry and one scan match.
  double max_time_gap = 5.0;
  /// Scans with returns on fewer than this fraction of their beams (an open hall, most beams
  /// at "no return") are reported as sparse: tracked, but on few points.
  double min_return_fraction = 0.25;
};

/// When a scan becomes a keyframe (a pose-graph node).
struct KeyframeOptions {
  double min_translation = 0.25;  ///< m moved since the last keyframe
  double min_rotation = 0.25;     ///< rad turned since the last keyframe
};

/// The local map each scan is tracked against: the points of the last keyframes.
struct LocalMapOptions {
  int keyframes = 12;        ///< how many recent keyframes form the local map
  double voxel_size = 0.05;  ///< m, voxel filter of the merged local map
};

/// Re-search of a poor tracking match. ICP's basin is a few tenths of a radian wide and
/// odometry that lags a fast spin can start it outside (on ACES's corner spins odometry's
/// heading step is 0.29 rad off in one scan; ICP then settles 0.2 rad wrong at an RMSE of
/// 0.19 m, six times its usual, and tracking keeps the error). A match that failed, or
/// converged with an RMSE above max_rmse, is searched again by the correlative matcher over
/// these windows around odometry's guess against the local map, and ICP from the best
/// placement replaces it when that is a good match (RMSE at most max_rmse, no fewer inliers):
/// a slightly better poor match is as likely the same ambiguity placed elsewhere.
/// A match still poor after that (or with the search off) whose correction of odometry's
/// guess odometry's own noise cannot explain (chi2 against OdometryCovariance above
/// odometry_gate) is not used: the scan is placed by odometry, as where ICP fails. Fused with
/// odometry, a poor match still carries the confidence of a hundred points, and on Intel's
/// stretch of timestamps stepping back at t = 2259-2264 s a dozen poor matches in a row
/// (RMSE 0.15-0.19 m, corrections up to 0.15 rad on steps of a few centimetres) turned the
/// trajectory by 9.8 degrees (tracking alone: 1.7), enough for a later large loop to fall
/// outside its search window.
/// A poor match that odometry can explain (the first scan after a long gap, half overlapping)
/// is still fused. Off by default: over 20 draws it keeps every Intel draw of tracking's
/// point-to-point weight 0.1 (0.0143-0.0147 m, where 0.1 alone lost two of 25) but not ACES's
/// (0.0662, 0.1207, 0.0815 m), and with the default weight it moves no mean beyond noise
/// while the shipped office world's keyframe recall falls to 0.848 (bench/RESULTS.md, seventh
/// session).
struct TrackingRecoveryOptions {
  bool enabled = true;
  bool odometry_when_poor = false;  ///< place a scan whose poor match contradicts odometry by odometry
  double odometry_gate = 16.27;    ///< chi2 (3 dof, 99.9 %) of that contradiction
  double max_rmse = 0.08;        ///< m
  double linear_window = 0.5;    ///< m, half width
  double angular_window = 0.5;   ///< rad, half width
  double map_radius = 10.0;      ///< m; local-map points within this of the newest keyframe
  /// The local map's likelihood field; four levels (a 0.4 m coarsest cell) suffice for
  /// the small window.
  LikelihoodGridOptions grid{.levels = 4};
};

/// A second, lighter point-to-line polish of a good tracking match (PolishAgain). The polish's
/// point-to-point term pulls the pose towards the local map's samples, which along a wall
/// seen at a grazing angle lie up to a sample spacing behind the true correspondence: it
/// biases each step towards no motion (tracking alone measured 0.9906 of the building world's
/// path length, 0.9985 polished again: PipelineSim.GoodMatchesPolishedAgainKeepTheTrackedLength).
/// A lighter weight for every match lets a poor one slide where the point-to-line error is
/// flat, so the first polish keeps tracking_icp's weight and only a match whose RMSE is then
/// at most tracking_recovery.max_rmse is polished again with this one. Over 35 keyframe draws
/// (bench/RESULTS.md, eighth session) it is better on Intel (median 0.0151 -> 0.0145 m, every
/// draw), office (0.0071 -> 0.0055) and building (0.0124 -> 0.0083 m, ATE 0.095 -> 0.033 m)
/// and no worse on ACES (0.0400 -> 0.0397) or, over 60 new worlds, the corridor. It lost a
/// large loop in 3 of 105 runs (Intel, ACES, building); a change that should change nothing
/// (the local map's voxel 0.05 -> 0.0501 m) loses 8 from the old defaults and 4 from the new,
/// so those losses are the pipeline's knife-edge loops, not this polish's.
struct TrackingPolishOptions {
  double good_match_point_to_point_weight = 0.1;  ///< negative = no second polish
};

/// Noise of the wheel odometry between two poses, used where ICP is degenerate or fails:
/// sigma_xy = translation_noise * distance + floor, sigma_theta = rotation_noise * |angle| +
/// translation_rotation_noise * distance + floor.
struct OdometryNoise {
  double translation_noise = 0.1;            ///< m per m
  double rotation_noise = 0.1;               ///< rad per rad
  double translation_rotation_noise = 0.05;  ///< rad per m
  double translation_floor = 0.01;           ///< m
  double rotation_floor = 0.005;             ///< rad
};

/// Model error added to every scan-match covariance: ICP's Hessian covariance ignores
/// correlated and systematic errors and is far too confident on its own.
struct MatchNoiseFloor {
  double translation = 0.01;  ///< m (one sigma)
  double rotation = 0.0005;   ///< rad (one sigma)
};

/// Loop-closure candidate search and verification.
struct LoopClosureOptions {
  bool enabled = true;
  /// Candidates lie within base_radius + sigma_scale * sigma of the current pose, where sigma
  /// is the largest standard deviation of the current pose's marginal position covariance.
  double base_radius = 1.5;        ///< m
  /// The graph's marginals come from scan-match information that is too confident about
  /// drift over long loops; the search radius, windows and gate use the covariance scaled
  /// by this (4 = twice the standard deviation).
  double uncertainty_scale = 4.0;
  /// Keep degenerate (corridor) and ambiguous closures as partial constraints without their
  /// axis; false rejects them.
  bool accept_degenerate = true;
  /// The current pose's marginal is its uncertainty relative to the first keyframe, metres
  /// after a long pass; a candidate a few keyframes back on the same pass is known far better
  /// relative to it. true: the chi2 gate of each candidate uses the covariance accumulated
  /// along the keyframe chain from it to the current keyframe (an upper bound on their
  /// relative uncertainty: other edges only shrink it) where that is smaller than the
  /// marginal. The search radius and the correlative window keep the marginal (searching
  /// wider costs time, not correctness).
  bool chain_gate = true;
  double sigma_scale = 3.0;
  double max_radius = 8.0;         ///< m
  /// Keyframes closer than this along the travelled path are the recent chain, not loops.
  double min_path_distance = 4.0;  ///< m
  int max_candidates = 5;          ///< verified per keyframe: the nearest of each earlier traversal
  /// A traversal tied by a closure within this many keyframes is not verified again.
  int skip_after_closure = 4;
  /// A candidate's submap: its keyframe and this many neighbours on each side.
  int submap_half_width = 3;
  double submap_radius = 12.0;     ///< m; submap points farther from the candidate are dropped
  /// Acceptance: ICP converged with at least this inlier ratio and at most this RMSE...
  double min_inlier_ratio = 0.6;
  double max_rmse = 0.06;          ///< m
  /// ...and the closure is consistent with the graph: Mahalanobis^2 of the residual against
  /// the current estimate below this (chi2, 3 dof; 16.27 = 99.9%).
  double chi2_gate = 16.27;
  /// Below these uncertainties ICP from the estimate verifies a candidate directly; above,
  /// a correlative search over +-window_sigmas sigma (clamped) finds ICP's starting point.
  double icp_only_sigma = 0.1;         ///< m
  double icp_only_sigma_theta = 0.03;  ///< rad
  double window_sigmas = 3.0;
  double min_linear_window = 0.3;      ///< m
  double max_linear_window = 3.0;      ///< m
  double min_angular_window = 0.1;     ///< rad
  double max_angular_window = 0.5;     ///< rad
  double min_correlative_score = 0.3;  ///< mean likelihood of the source points in [0, 1]
  /// Ambiguity: when the correlative search also finds a placement farther than
  /// ambiguity_distance from its best one scoring at least ambiguity_ratio of it (a corridor
  /// with a row of identical doors), the scan fits in two places and the best may be the
  /// wrong one: the closure is kept without the direction between them, as a degenerate
  /// one is without its axis (0 = no test). Over five draws of the keyframe threshold
  /// (0.245-0.255 m, bench/RESULTS.md) this kept ACES out of its failure mode (relations mean
  /// 0.055 m, worst 0.077 m; without the test 0.079 m, worst 0.124 m) and Intel at 0.0183 m;
  /// on the simulated worlds the relations error was no worse (office 0.0155 vs 0.0167 m,
  /// building 0.0183 vs 0.0188, corridor 0.0529 vs 0.0515) and the ATE 0.004-0.007 m worse
  /// in the mean, within the draws' spread: it only ever drops information.
  double ambiguity_distance = 0.5;     ///< m
  double ambiguity_ratio = 0.9;
  LikelihoodGridOptions grid;          ///< the candidate submap's likelihood field
  /// Dense refinement after the online pass: ICP-only closures between keyframes within
  /// refine_radius of each other in the closed-loop estimate (0 = off), every refine_stride-th
  /// keyframe, accepted when the correction is below the bounds.
  double refine_radius = 1.0;              ///< m
  int refine_stride = 2;
  double refine_max_correction = 0.3;      ///< m
  double refine_max_correction_theta = 0.1;  ///< rad
  /// Robust kernel on loop-closure edges in the back end (second line of defence).
  RobustKernel kernel{RobustKernelType::kDcs, 10.0};
};

/// Points of a scan that the local map's keyframes saw through (MovedPoints) are left out of
/// tracking and of the keyframe made from the scan: something moved in there since. On ACES
/// an operator walks a metre ahead and to the left of the robot through its corridors; where
/// the walls fix nothing along a corridor, those few points fix the motion along it, to none:
/// tracking alone moved 2.04 m where odometry moved 2.54 m over t = 1006-1011 s, and loop
/// closure then had 1.6 m to correct. The scan is tracked first with all its points; the
/// points are told where that match placed it, when it is good (usable, RMSE at most
/// tracking_recovery.max_rmse: odometry's guess is too rough on a turn, a poor match can be as
/// wrong); and if any moved, it is tracked again from odometry's guess without them. The
/// keyframe made from the scan keeps them apart: the local map holds them (what is still there
/// a moment later), loop closure does not (it will not be there at a revisit). Over 35 keyframe
/// draws (bench/RESULTS.md, tenth session): ACES 0.0397 -> 0.0385 m (median; the worst 0.1178
/// -> 0.0420, no loop lost), Intel 0.0145 m (the worst 0.2489 -> 0.0148), the simulated worlds
/// no worse. Leaving them out of the local map too cost the building world's ATE (0.031 ->
/// 0.051 m); keeping them in loop closure lost an ACES loop (0.45 m) and two of Intel's.
struct DynamicFilterOptions {
  bool enabled = true;
  DynamicPointOptions points;
};

struct PipelineConfig {
  InputChecks input;
  PreprocessOptions preprocess;
  KeyframeOptions keyframes;
  LocalMapOptions local_map;
  IcpOptions tracking_icp;
  TrackingRecoveryOptions tracking_recovery;
  TrackingPolishOptions tracking_polish;
  DynamicFilterOptions dynamic_filter;
  IcpOptions loop_icp;
  OdometryNoise odometry_noise;
  MatchNoiseFloor match_noise;
  LoopClosureOptions loop_closure;
  OptimizerOptions optimizer;  ///< used on each loop closure and at the end
  int final_iterations = 30;   ///< iterations of the final optimisation
};

/// The defaults, tuned on Intel, ACES and the simulated datasets together.
PipelineConfig DefaultPipelineConfig();

}  // namespace slam2d
