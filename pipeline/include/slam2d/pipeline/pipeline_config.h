// SPDX-License-Identifier: MIT
// Every parameter of the SLAM pipeline, with its default: `PipelineConfig{}` is the default
// pipeline. What each parameter does, its unit and its bounds are written once, in the table
// of the config library (config/src/pipeline_parameters.cpp), which reads and prints them
// (`slam2d run --print-config`) and generates docs/parameters.md.
#pragma once

#include <numbers>

#include "slam2d/backend/optimizer.h"
#include "slam2d/backend/robust_kernel.h"
#include "slam2d/core/bag_read_options.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/free_space.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"
#include "slam2d/pipeline/map_consistency.h"

namespace slam2d {

/// Thresholds of the input checks: they only decide what is reported as degraded
/// (PipelineStats, warnings); no estimate depends on them.
struct InputChecks {
  double max_time_gap = 5.0;          ///< s
  double min_return_fraction = 0.25;  ///< of a scan's beams
};

/// When a scan becomes a keyframe (a pose-graph node).
struct KeyframeOptions {
  double min_translation = 0.25;  ///< m
  double min_rotation = 0.25;     ///< rad
};

/// The local map each scan is tracked against: the points of the last keyframes.
struct LocalMapOptions {
  int keyframes = 12;
  double voxel_size = 0.05;  ///< m
};

/// Re-search of a poor tracking match by the correlative matcher, and what is done with a
/// match that stays poor.
struct TrackingRecoveryOptions {
  bool enabled = true;
  bool odometry_when_poor = false;
  double odometry_gate = 16.27;  ///< chi2, 3 dof
  double max_rmse = 0.08;        ///< m
  double linear_window = 0.5;    ///< m, half width
  double angular_window = 0.5;   ///< rad, half width
  double map_radius = 10.0;      ///< m
  LikelihoodGridOptions grid{.levels = 4};
};

/// A second, lighter point-to-line polish of a good tracking match (PolishAgain).
struct TrackingPolishOptions {
  double good_match_point_to_point_weight = 0.1;  ///< negative = no second polish
};

/// Noise of the wheel odometry between two poses, used where ICP is degenerate or fails:
/// sigma_xy = translation_noise * distance + translation_floor, sigma_theta = rotation_noise *
/// |angle| + translation_rotation_noise * distance + rotation_floor.
struct OdometryNoise {
  double translation_noise = 0.1;            ///< m per m
  double rotation_noise = 0.1;               ///< rad per rad
  double translation_rotation_noise = 0.05;  ///< rad per m
  double translation_floor = 0.01;           ///< m
  double rotation_floor = 0.005;             ///< rad
};

/// What predicts each scan's motion for tracking.
enum class MotionPrior {
  kAuto,              ///< odometry where the log has it, else constant velocity
  kOdometry,          ///< the log's odometry always (identity where it has none)
  kConstantVelocity,  ///< the previous scan's tracked motion (and standing still, the better)
};

/// The motion prior, and the noise of its constant-velocity prediction (the same model as
/// OdometryNoise, over the predicted increment).
struct MotionPriorOptions {
  MotionPrior source = MotionPrior::kAuto;
  OdometryNoise constant_velocity_noise{.translation_noise = 0.3,
                                        .rotation_noise = 0.3,
                                        .translation_rotation_noise = 0.1,
                                        .translation_floor = 0.05,
                                        .rotation_floor = 0.02};
};

/// Model error added to every scan-match covariance (one sigma each).
struct MatchNoiseFloor {
  double translation = 0.01;  ///< m
  double rotation = 0.0005;   ///< rad
};

/// Loop-closure candidate search and verification, and the dense refinement after the
/// online pass.
struct LoopClosureOptions {
  bool enabled = true;
  double base_radius = 1.5;  ///< m
  double uncertainty_scale = 4.0;
  bool accept_degenerate = true;
  bool chain_gate = true;
  bool path_regions = false;
  double sigma_scale = 3.0;
  /// The search region's drift model (a sigma per chain edge; the table says how it is used).
  double drift_translation_floor = 0.002;  ///< m per keyframe
  double drift_translation_rate = 0.01;    ///< m per m
  double drift_rotation_floor = 0.001;     ///< rad per keyframe
  double drift_rotation_rate = 0.01;       ///< rad per rad
  double max_radius = 50.0;                ///< m, safety bound
  double min_path_distance = 4.0;  ///< m
  int max_candidates = 5;
  int skip_after_closure = 4;   ///< keyframes
  int submap_half_width = 3;    ///< keyframes
  /// The submap of a pass seen the other way round (the table says how it works); 0 = off.
  int reverse_submap_back = 10;  ///< keyframes
  /// The submap of a candidate searched over a wide window (the table says how it works).
  double submap_window_reach = 0.0;  ///< of the window; 0 = off
  double submap_radius = 12.0;  ///< m
  double min_inlier_ratio = 0.6;
  double max_rmse = 0.06;              ///< m
  double chi2_gate = 16.27;            ///< chi2, 3 dof
  double icp_only_sigma = 0.1;         ///< m
  double icp_only_sigma_theta = 0.03;  ///< rad
  double window_sigmas = 3.0;
  double min_linear_window = 0.3;      ///< m
  double max_linear_window = 50.0;     ///< m, safety bound
  double min_angular_window = 0.1;     ///< rad
  double max_angular_window = 3.14159265358979;  ///< rad, safety bound
  double min_correlative_score = 0.3;  ///< mean likelihood in [0, 1]
  /// The context check of closures found by a wide search or correcting the estimate by more
  /// than context_correction (the table says how it works).
  double context_window = 3.0;            ///< m; 0 = no check
  double context_correction = 0.5;        ///< m
  double context_path = 10.0;             ///< m of path
  double context_radius = 15.0;           ///< m
  double context_agreement = 0.3;         ///< m
  double context_agreement_theta = 0.05;  ///< rad
  /// The free-space check (the table says how it works): the largest fraction of either
  /// keyframe's points that the other's neighbours saw through.
  double max_free_space_conflict = 0.05;  ///< fraction; 1 = no check
  DynamicPointOptions free_space{.margin = 0.3, .min_through = 2};
  double ambiguity_distance = 0.5;     ///< m; 0 = no ambiguity test
  double ambiguity_ratio = 0.9;
  LikelihoodGridOptions grid;
  double refine_radius = 1.0;                         ///< m; 0 = no refinement
  int refine_stride = 2;                              ///< keyframes
  double refine_max_correction = 0.3;                 ///< m
  double refine_max_correction_theta = 0.1;           ///< rad
  /// Loops the map check finds missed, searched again after the final optimisation (the
  /// table says how it works).
  bool repair = true;
  double repair_window = 5.0;           ///< m
  double repair_angular_window = 0.35;  ///< rad
  int repair_stride = 3;                ///< keyframes
  int repair_min_closures = 2;
  RobustKernel kernel{RobustKernelType::kDcs, 10.0};  ///< on loop closures, final optimisation
};

/// Points of a scan that the local map's keyframes saw through (MovedPoints) are left out of
/// tracking and of loop closure.
struct DynamicFilterOptions {
  bool enabled = true;
  DynamicPointOptions points;
};

/// Localisation in a saved map (Localizer, `slam2d localize`, the start of `run --resume`).
struct LocalizerOptions {
  /// Tracking's ICP with a narrower first gate and fewer iterations: against a fixed map the
  /// prediction is rarely more than a few cm off.
  IcpOptions icp{.max_iterations = 15,
                 .max_correspondence_distance = 0.3,
                 .degeneracy_ratio = 50.0,
                 .point_to_line_iterations = 5,
                 .point_to_point_weight = 0.3};
  double map_voxel_size = 0.05;  ///< m; the keyframes' points are merged on this grid
  /// A match is good when its inliers reach this fraction of the scan's points...
  double min_inlier_ratio = 0.6;
  double max_rmse = 0.08;  ///< m; ...and their RMSE stays below this
  /// This many poor matches in a row (placed by the motion prior meanwhile): the robot is lost
  /// and searched for globally again (kidnapped, or the map does not cover where it is).
  int lost_after = 10;
  /// Global search: the correlative matcher over the whole map at every heading.
  LikelihoodGridOptions global_grid{
      .resolution = 0.1, .sigma = 0.1, .levels = 6, .max_extent = 400.0};
  /// rad; ICP refines the placement found, so a coarse step serves (40 ms per search on the
  /// office, against 80 ms at 0.5 deg, with the same placements)
  double global_angular_step = 1.0 * std::numbers::pi / 180.0;
  double global_min_score = 0.45;  ///< a best placement scoring less is no placement
  /// A placement with another beyond this distance (m) scoring ambiguity_ratio of it is
  /// ambiguous (a row of identical rooms): the search waits for a later scan.
  double ambiguity_distance = 1.0;
  double ambiguity_ratio = 0.92;
  /// Good matches in a row, from a global placement on, that confirm it.
  int confirm_scans = 3;
  /// While searching, the global search runs on every this-many-th scan (bounds its cost on
  /// a log that leaves the map; a corridor's scans stay ambiguous for a while anyway).
  int search_every = 5;
};

/// The pipeline's parameters. Where the pipeline's default of a component differs from the
/// component library's own, it is set here.
struct PipelineConfig {
  InputChecks input;
  /// A ROS bag's topics and frames; only the log reader uses them (YAML section input too).
  BagReadOptions bag;
  PreprocessOptions preprocess{.min_range = 0.1, .max_range = 30.0, .voxel_size = 0.05};
  KeyframeOptions keyframes;
  LocalMapOptions local_map;
  IcpOptions tracking_icp{.max_correspondence_distance = 0.5,
                          .degeneracy_ratio = 50.0,
                          .point_to_line_iterations = 10,
                          .point_to_point_weight = 0.3};
  TrackingRecoveryOptions tracking_recovery;
  TrackingPolishOptions tracking_polish;
  DynamicFilterOptions dynamic_filter;
  IcpOptions loop_icp{.max_iterations = 40,
                      .max_correspondence_distance = 0.6,
                      .degeneracy_ratio = 25.0,
                      .point_to_line_iterations = 10,
                      .point_to_point_weight = 0.3};
  OdometryNoise odometry_noise;
  MotionPriorOptions motion_prior;
  MatchNoiseFloor match_noise;
  LoopClosureOptions loop_closure;
  /// Each re-optimisation on a loop closure (GN); the final optimisation's Levenberg-Marquardt
  /// starts from these too, damped from the start (no watchdog phase, lm_watchdog_steps 0).
  OptimizerOptions optimizer{.solver = Solver::kGaussNewton,
                             .max_iterations = 6,
                             .relative_chi2_tolerance = 1e-5,
                             .step_tolerance = 1e-5,
                             .lm_watchdog_steps = 0};
  int final_iterations = 30;  ///< Levenberg-Marquardt iterations of the final optimisation
  /// The check of the map against its own scans after the final optimisation (only reads).
  MapConsistencyOptions map_consistency;
  /// Localisation in a saved session's map; its scans are preprocessed as `preprocess` says.
  LocalizerOptions localization;
};

/// The default pipeline, tuned on Intel, ACES and the simulated datasets together.
inline PipelineConfig DefaultPipelineConfig() { return PipelineConfig{}; }

}  // namespace slam2d
