// SPDX-License-Identifier: MIT
// The table of the pipeline's parameters (see pipeline_parameters.h): loop closure's and the
// back end's sections.
#include "parameter_rows.h"

namespace slam2d {
namespace {

using Lc = LoopClosureOptions;
using Opt = OptimizerOptions;
constexpr auto kLc = &PipelineConfig::loop_closure;
constexpr auto kOpt = &PipelineConfig::optimizer;

template <EdgeKind kind>
ParameterRef KernelOf(PipelineConfig& c) {
  return &c.optimizer.kernels[static_cast<std::size_t>(kind)];
}

void AddSearchRows(ParameterRows& rows) {
  // clang-format off
  rows.insert(rows.end(), {
    {"loop_closure", "enabled", At<kLc, &Lc::enabled>, "", "search for loop closures at all"},
    {"loop_closure", "base_radius", At<kLc, &Lc::base_radius>, "m",
     "candidates lie within base_radius + sigma_scale * sigma of the current pose (at most "
     "max_radius), sigma the largest position std of the search region: the back end's marginal "
     "(times uncertainty_scale) at the last re-optimisation, propagated since along the keyframe "
     "chain with each edge's covariance plus the drift model's (drift_*)", 0, 1e3},
    {"loop_closure", "uncertainty_scale", At<kLc, &Lc::uncertainty_scale>, "",
     "the back end's marginal covariance, where the search region restarts after a closure, and "
     "the chi2 gate's covariance are scaled by this (4 = twice the std)", 0.01, 1e4},
    {"loop_closure", "drift_translation_floor", At<kLc, &Lc::drift_translation_floor>, "m",
     "the search region's drift model: each chain edge adds an independent error of sigma_xy = "
     "drift_translation_floor + drift_translation_rate * its length and sigma_theta = "
     "drift_rotation_floor + drift_rotation_rate * |its turn|, the systematic error of scan "
     "matching its covariance leaves out; calibrated so the 3-sigma region holds the true "
     "relative pose of every ground-truth relation of Intel, ACES and the shipped worlds "
     "(bench/pipeline/drift_calibration.py OUT RELATIONS 10 search)", 0, 10},
    {"loop_closure", "drift_translation_rate", At<kLc, &Lc::drift_translation_rate>, "m/m",
     "see drift_translation_floor", 0, 10},
    {"loop_closure", "drift_rotation_floor", At<kLc, &Lc::drift_rotation_floor>, "rad",
     "see drift_translation_floor", 0, 10},
    {"loop_closure", "drift_rotation_rate", At<kLc, &Lc::drift_rotation_rate>, "rad/rad",
     "see drift_translation_floor", 0, 10},
    {"loop_closure", "accept_degenerate", At<kLc, &Lc::accept_degenerate>, "",
     "keep degenerate (corridor) and ambiguous closures as partial constraints without their "
     "axis; false rejects them"},
    {"loop_closure", "chain_gate", At<kLc, &Lc::chain_gate>, "",
     "gate each candidate with the covariance accumulated along the keyframe chain from it to "
     "the current keyframe (an upper bound on their relative uncertainty) where that is smaller "
     "than the current pose's marginal; the search radius and window keep the marginal"},
    {"loop_closure", "path_regions", At<kLc, &Lc::path_regions>, "",
     "give each candidate its own search radius and window where smaller than the region "
     "above: the current keyframe's covariance relative to it along the graph's least "
     "uncertain path (chain edges with the drift model, and loop closures); faster on large "
     "buildings, but off: there it admits look-alike closures (bench/RESULTS.md, section 5b)"},
    {"loop_closure", "sigma_scale", At<kLc, &Lc::sigma_scale>, "",
     "the search radius grows by this many position stds (see base_radius)", 0, 100},
    {"loop_closure", "max_radius", At<kLc, &Lc::max_radius>, "m",
     "safety bound of the search radius, far beyond any real drift: the search reaches as far "
     "as the search region says", 0, 1e3},
    {"loop_closure", "min_path_distance", At<kLc, &Lc::min_path_distance>, "m",
     "keyframes closer than this along the travelled path are the recent chain, not loops",
     0, 1e4},
    {"loop_closure", "max_candidates", At<kLc, &Lc::max_candidates>, "",
     "candidates verified per keyframe: the nearest of each earlier traversal", 0, 1000},
    {"loop_closure", "skip_after_closure", At<kLc, &Lc::skip_after_closure>, "",
     "a traversal tied by a closure within this many keyframes is not verified again", 0, 1000},
    {"loop_closure", "submap_half_width", At<kLc, &Lc::submap_half_width>, "",
     "a candidate's submap: its keyframe and this many neighbours on each side", 0, 100},
    {"loop_closure", "reverse_submap_back", At<kLc, &Lc::reverse_submap_back>, "",
     "a candidate passed the other way round (headings over 135 deg apart): its submap reaches "
     "this many keyframes back along its pass, where the current scan looks, and a full "
     "closure to it needs the context check; 0 = off", 0, 100},
    {"loop_closure", "submap_window_reach", At<kLc, &Lc::submap_window_reach>, "",
     "a candidate searched over a correlative window of half width w: its submap also holds the "
     "keyframes within min(submap_window_reach * w, submap_radius) metres of path on each side, "
     "along the candidate's pass as far as the window reaches (the estimate's nearest keyframe "
     "of a traversal can lie that far from the place); off (0): at 1 it keeps Intel's large "
     "loop in every draw and the random buildings' maps straighter, but loses ACES's in 3 of "
     "35 draws (bench/RESULTS.md, section 5b)", 0, 100},
    {"loop_closure", "submap_radius", At<kLc, &Lc::submap_radius>, "m",
     "submap points farther than this from the candidate are dropped", 0.5, 1e3},
  });
  // clang-format on
}

void AddVerificationRows(ParameterRows& rows) {
  // clang-format off
  rows.insert(rows.end(), {
    {"loop_closure", "min_inlier_ratio", At<kLc, &Lc::min_inlier_ratio>, "",
     "a closure is accepted when loop_icp converged with at least this inlier ratio...", 0, 1},
    {"loop_closure", "max_rmse", At<kLc, &Lc::max_rmse>, "m", "...at most this RMSE...", 0, 10},
    {"loop_closure", "chi2_gate", At<kLc, &Lc::chi2_gate>, "chi2",
     "...and the closure agrees with the graph: its Mahalanobis^2 residual against the current "
     "estimate is below this (3 dof; 16.27 = 99.9 %)", 0, 1e9},
    {"loop_closure", "icp_only_sigma", At<kLc, &Lc::icp_only_sigma>, "m",
     "below this position std (and icp_only_sigma_theta) ICP from the estimate verifies a "
     "candidate directly; above, a correlative search finds ICP's starting point", 0, 100},
    {"loop_closure", "icp_only_sigma_theta", At<kLc, &Lc::icp_only_sigma_theta>, "rad",
     "the heading std of that test", 0, 7},
    {"loop_closure", "window_sigmas", At<kLc, &Lc::window_sigmas>, "",
     "the correlative search covers +- this many stds, clamped to the windows below", 0, 100},
    {"loop_closure", "min_linear_window", At<kLc, &Lc::min_linear_window>, "m",
     "smallest half width of the search in x and y", 0, 100},
    {"loop_closure", "max_linear_window", At<kLc, &Lc::max_linear_window>, "m",
     "safety bound of the search's half width in x and y", 0, 1e3},
    {"loop_closure", "min_angular_window", At<kLc, &Lc::min_angular_window>, "rad",
     "smallest half width of the search in heading", 0, 3.2},
    {"loop_closure", "max_angular_window", At<kLc, &Lc::max_angular_window>, "rad",
     "safety bound of the search's half width in heading", 0, 3.2},
    {"loop_closure", "min_correlative_score", At<kLc, &Lc::min_correlative_score>, "",
     "a correlative match needs at least this mean likelihood of its points (in [0, 1])", 0, 1},
    {"loop_closure", "context_window", At<kLc, &Lc::context_window>, "m",
     "a closure found with a correlative window wider than this (more than one period of a "
     "building's repeating structure: doors 3-4 m apart, parallel corridors 5-10 m) is searched "
     "again with the recent keyframes' points against the candidate's surroundings over the same "
     "window, and kept only when that match is unambiguous and agrees with it (0 = no check)",
     0, 1e3},
    {"loop_closure", "context_correction", At<kLc, &Lc::context_correction>, "m",
     "...and so is one from a narrower window that corrects the estimate by more than this in "
     "the directions it observes (a look-alike a metre off can score nearly as well as the "
     "right placement; 1000 = wide searches only)", 0, 1e3},
    {"loop_closure", "context_path", At<kLc, &Lc::context_path>, "m",
     "the context: the keyframes of the last this many metres of path, and the candidate's "
     "keyframes within this many metres of path of it", 0, 1e4},
    {"loop_closure", "context_radius", At<kLc, &Lc::context_radius>, "m",
     "the recent keyframes' points within this of the newest keyframe", 0.5, 1e3},
    {"loop_closure", "context_agreement", At<kLc, &Lc::context_agreement>, "m",
     "the context's match agrees with the closure within this, in the directions the closure "
     "observes...", 0, 100},
    {"loop_closure", "context_agreement_theta", At<kLc, &Lc::context_agreement_theta>, "rad",
     "...and this in heading", 0, 3.2},
    {"loop_closure", "max_free_space_conflict", At<kLc, &Lc::max_free_space_conflict>, "",
     "a closure is rejected when more than this fraction of one keyframe's points, placed by the "
     "match, lie where the other keyframe and its submap neighbours saw through (free_space_*): "
     "a right closure has few such points (a person, a door that moved), a scan placed a door "
     "period along a corridor many (1 = no check)", 0, 1},
    {"loop_closure", "free_space_margin", At<kLc, &Lc::free_space, &DynamicPointOptions::margin>,
     "m", "both beams beside a point must end this much beyond it to see through it", 0, 100},
    {"loop_closure", "free_space_min_through",
     At<kLc, &Lc::free_space, &DynamicPointOptions::min_through>, "",
     "views that must see through a point (and more than hit it) for it to count", 1, 1000},
    {"loop_closure", "ambiguity_distance", At<kLc, &Lc::ambiguity_distance>, "m",
     "when the correlative search also finds a placement farther than this from its best one, "
     "scoring at least ambiguity_ratio of it (a corridor with a row of identical doors), the "
     "scan fits in two places: the closure is kept without the direction between them, as a "
     "degenerate one is without its axis (0 = no test)", 0, 100},
    {"loop_closure", "ambiguity_ratio", At<kLc, &Lc::ambiguity_ratio>, "",
     "the second placement's score, as a fraction of the best, from which the match is "
     "ambiguous (see ambiguity_distance)", 0, 1},
  });
  // clang-format on
}

void AddRefinementRows(ParameterRows& rows) {
  // clang-format off
  rows.insert(rows.end(), {
    {"loop_closure", "refine_radius", At<kLc, &Lc::refine_radius>, "m",
     "after the online pass, ICP-only closures between keyframes within this of each other in "
     "the closed-loop estimate (0 = no refinement)", 0, 100},
    {"loop_closure", "refine_stride", At<kLc, &Lc::refine_stride>, "",
     "every refine_stride-th keyframe is refined", 1, 1000},
    {"loop_closure", "refine_max_correction", At<kLc, &Lc::refine_max_correction>, "m",
     "a refinement closure is accepted when it corrects the estimate by less than this...",
     0, 100},
    {"loop_closure", "refine_max_correction_theta", At<kLc, &Lc::refine_max_correction_theta>,
     "rad", "...and less than this in heading", 0, 3.2},
    {"loop_closure", "repair", At<kLc, &Lc::repair>, "",
     "when the map check finds a region one traversal hits where another saw through (a missed "
     "loop), the later traversal's keyframes (every repair_stride-th) are searched against the "
     "other's nearest keyframe over repair_window and repair_angular_window, with loop "
     "closure's checks (no ambiguity, no degeneracy, free space); optimised in, those that "
     "disagree with the others by more than context_agreement are left out, and the rest are "
     "kept when at least repair_min_closures remain and they halve the map check's contradicted "
     "endpoints and lower its region count; then the map is refined and checked again (up to "
     "three rounds)"},
    {"loop_closure", "repair_window", At<kLc, &Lc::repair_window>, "m",
     "see repair: the search's half width in x and y", 0, 100},
    {"loop_closure", "repair_angular_window", At<kLc, &Lc::repair_angular_window>, "rad",
     "see repair: the search's half width in heading", 0, 3.2},
    {"loop_closure", "repair_stride", At<kLc, &Lc::repair_stride>, "",
     "see repair: every this-many-th keyframe of the later traversal is searched", 1, 1000},
    {"loop_closure", "repair_min_closures", At<kLc, &Lc::repair_min_closures>, "",
     "see repair: closures a region's repair needs", 1, 1000},
    {"loop_closure", "kernel", At<kLc, &Lc::kernel>, "",
     "robust kernel on the loop-closure edges in the final optimisation, where a false closure "
     "is the one edge left with a large error"},
  });
  // clang-format on
}

}  // namespace

void AddLoopClosureRows(ParameterRows& rows) {
  AddSearchRows(rows);
  AddVerificationRows(rows);
  AddGridRows<kLc, &Lc::grid>(rows, "loop_closure");
  AddRefinementRows(rows);
}

void AddOptimizerRows(ParameterRows& rows) {
  using Pcg = PcgOptions;
  // clang-format off
  rows.insert(rows.end(), {
    {"optimizer", "solver", At<kOpt, &Opt::solver>, "",
     "Gauss-Newton (gn) or Levenberg-Marquardt (lm)"},
    {"optimizer", "max_iterations", At<kOpt, &Opt::max_iterations>, "",
     "iterations per re-optimisation", 1, 1000},
    {"optimizer", "relative_chi2_tolerance", At<kOpt, &Opt::relative_chi2_tolerance>, "",
     "stop when an accepted step lowers the robust cost by less than this fraction", 0, 1},
    {"optimizer", "step_tolerance", At<kOpt, &Opt::step_tolerance>, "m, rad",
     "stop when an accepted step's largest component is below this", 0, 1},
    {"optimizer", "lm_scale_by_diagonal", At<kOpt, &Opt::lm_scale_by_diagonal>, "",
     "Levenberg-Marquardt damps (H + lambda D): true D = diag(H) and lambda starts at lm_tau "
     "(Marquardt's scaling); false D = I and lambda starts at lm_tau * max diag(H)"},
    {"optimizer", "lm_tau", At<kOpt, &Opt::lm_tau>, "",
     "the initial damping (see lm_scale_by_diagonal)", 1e-20, 1e6},
    {"optimizer", "lm_max_rejections", At<kOpt, &Opt::lm_max_rejections>, "",
     "Levenberg-Marquardt gives up after this many rejected steps in a row", 1, 1000},
    {"optimizer", "lm_watchdog_steps", At<kOpt, &Opt::lm_watchdog_steps>, "",
     "Levenberg-Marquardt first takes undamped steps, kept while one of this many in a row "
     "brings the cost below the best so far, then damps from the best point (0: damped from "
     "the start, as the pipeline does: its graphs start from the closed-loop estimate)",
     0, 1000},
    {"optimizer", "lm_watchdog_tau", At<kOpt, &Opt::lm_watchdog_tau>, "",
     "the damping after the watchdog gave up (as lm_tau)", 1e-20, 1e6},
    {"optimizer", "odometry_kernel", KernelOf<EdgeKind::kOdometry>, "",
     "robust kernel on odometry edges, in every optimisation"},
    {"optimizer", "scan_match_kernel", KernelOf<EdgeKind::kScanMatch>, "",
     "robust kernel on scan-match edges, in every optimisation"},
    {"optimizer", "loop_closure_kernel", KernelOf<EdgeKind::kLoopClosure>, "",
     "robust kernel on loop-closure edges in the re-optimisations on loop closure (none: a "
     "closure that passed the gate may still have a large error in its own metric, and a "
     "kernel would turn exactly those down before they act)"},
    {"optimizer", "factor", At<kOpt, &Opt::factor_method>, "",
     "the sparse Cholesky: block (slam2d's 3x3-block one), simplicial or supernodal "
     "(CHOLMOD's), auto (block for pose graphs)"},
    {"optimizer", "ordering", At<kOpt, &Opt::ordering>, "",
     "the fill-reducing ordering: amd, metis (nested dissection) or auto (AMD, or METIS where "
     "it needs fewer flops on a large graph)"},
    {"optimizer", "reuse_factor_below_step", At<kOpt, &Opt::reuse_factor_below_step>, "m, rad",
     "once an accepted step's largest component is below this, the next system is first "
     "solved by conjugate gradients preconditioned with the previous factor (0 = never)",
     0, 1e6},
    {"optimizer", "reuse_factor_min_flops", At<kOpt, &Opt::reuse_factor_min_flops>,
     "multiply-adds",
     "factor reuse only once a factorisation costs at least this (below it, factorising is "
     "as cheap as conjugate gradients)",
     0, 1e18},
    {"optimizer", "pcg_max_iterations", At<kOpt, &Opt::pcg, &Pcg::max_iterations>, "",
     "conjugate-gradient iterations on a reused factor before factorising afresh", 1, 1000},
    {"optimizer", "pcg_relative_tolerance", At<kOpt, &Opt::pcg, &Pcg::relative_tolerance>, "",
     "conjugate gradients converged when |b - A x| <= this * |b|", 0, 1},
    {"optimizer", "pcg_stop_when_too_slow", At<kOpt, &Opt::pcg, &Pcg::stop_when_too_slow>, "",
     "give conjugate gradients up from the third iteration on when their rate so far predicts "
     "more than pcg_max_iterations"},
    {"optimizer", "anchor_components", At<kOpt, &Opt::anchor_components>, "",
     "fix the first node of every disconnected component of the graph instead of failing"},
    {"optimizer", "final_iterations", At<&PipelineConfig::final_iterations>, "",
     "Levenberg-Marquardt iterations of the final optimisation", 0, 1000},
  });
  // clang-format on
}

}  // namespace slam2d
