// SPDX-License-Identifier: MIT
// Building blocks of the parameter table: a row's member, and the rows of the option structs
// that several sections share (ICP's, the likelihood field's).
#pragma once

#include <string_view>
#include <vector>

#include "slam2d/config/pipeline_parameters.h"

namespace slam2d {

using ParameterRows = std::vector<Parameter>;

/// The member reached from a config by the member pointers `Path`:
/// At<&PipelineConfig::loop_closure, &LoopClosureOptions::max_radius> is
/// &c.loop_closure.max_radius.
template <auto... Path>
ParameterRef At(PipelineConfig& c) {
  return &(c.*....*Path);
}

/// The correlative search's likelihood field at `Path` (a LikelihoodGridOptions).
template <auto... Path>
void AddGridRows(ParameterRows& rows, std::string_view section) {
  using G = LikelihoodGridOptions;
  // clang-format off
  rows.insert(rows.end(), {
    {section, "grid_resolution", At<Path..., &G::resolution>, "m",
     "edge of a fine cell of the likelihood field the correlative search scores on", 0.005, 1},
    {section, "grid_sigma", At<Path..., &G::sigma>, "m",
     "std of the Gaussian around each target point in that field", 0.005, 1},
    {section, "grid_cutoff_sigmas", At<Path..., &G::cutoff_sigmas>, "",
     "the likelihood is 0 farther than this many sigmas from every target point", 0.1, 100},
    {section, "grid_levels", At<Path..., &G::levels>, "",
     "resolution levels of the branch-and-bound search; level h bounds 2^h x 2^h fine cells",
     1, 12},
    {section, "grid_max_extent", At<Path..., &G::max_extent>, "m",
     "a target wider than this is an error (it bounds the field's memory)", 1, 1e5},
  });
  // clang-format on
}

/// The ICP options at `Path` (member pointers from PipelineConfig to an IcpOptions).
template <auto... Path>
void AddIcpRows(ParameterRows& rows, std::string_view section) {
  using I = IcpOptions;
  // clang-format off
  rows.insert(rows.end(), {
    {section, "max_iterations", At<Path..., &I::max_iterations>, "",
     "point-to-point iterations at most", 1, 1000},
    {section, "max_correspondence_distance", At<Path..., &I::max_correspondence_distance>, "m",
     "initial correspondence gate; after each iteration the gate becomes clamp(gate_rmse_factor "
     "* RMSE, min_correspondence_distance, gate): it only shrinks", 0.001, 100},
    {section, "min_correspondence_distance", At<Path..., &I::min_correspondence_distance>, "m",
     "the gate never shrinks below this", 0.001, 100},
    {section, "gate_rmse_factor", At<Path..., &I::gate_rmse_factor>, "",
     "the gate follows this many times the inliers' RMSE", 0.1, 1000},
    {section, "trim_fraction", At<Path..., &I::trim_fraction>, "",
     "only this fraction of the gated pairs, the closest ones, is used (1 = no trimming)",
     0.05, 1},
    {section, "kernel", At<Path..., &I::kernel>, "",
     "robust kernel on the point residuals r: huber w = min(1, c / r), cauchy w = 1 / (1 + "
     "(r / c)^2), or none"},
    {section, "kernel_scale", At<Path..., &I::kernel_scale>, "m", "the kernel's scale c", 1e-4, 10},
    {section, "translation_epsilon", At<Path..., &I::translation_epsilon>, "m",
     "converged when one update moves less than this and turns less than rotation_epsilon...",
     0, 1},
    {section, "rotation_epsilon", At<Path..., &I::rotation_epsilon>, "rad",
     "the turn of that test (see translation_epsilon)", 0, 1},
    {section, "relative_error_epsilon", At<Path..., &I::relative_error_epsilon>, "",
     "...or when the inliers' mean squared error changes by less than this fraction", 0, 1},
    {section, "min_points", At<Path..., &I::min_points>, "",
     "fewer source or target points: the match fails", 1, 1e6},
    {section, "min_correspondences", At<Path..., &I::min_correspondences>, "",
     "fewer inliers in any iteration: the match fails", 1, 1e6},
    {section, "min_inlier_ratio", At<Path..., &I::min_inlier_ratio>, "",
     "a converged match with fewer inliers than this fraction of the source points fails (low "
     "overlap; 0 = no test)", 0, 1},
    {section, "normal_neighbors", At<Path..., &I::normal_neighbors>, "",
     "target neighbours fitted with a line at a matched target point (its normal serves the "
     "information matrix and the point-to-line polish)", 3, 100},
    {section, "normal_radius", At<Path..., &I::normal_radius>, "m",
     "neighbours farther than this are left out of that fit", 0.001, 10},
    {section, "min_residual_std", At<Path..., &I::min_residual_std>, "m",
     "floor of the residual std that scales the information, so that a noise-free match does "
     "not claim unbounded certainty", 1e-5, 1},
    {section, "degeneracy_ratio", At<Path..., &I::degeneracy_ratio>, "",
     "the match is degenerate (a corridor) when the eigenvalue ratio of its marginal "
     "translation information exceeds this", 1, 1e12},
    {section, "point_to_line_iterations", At<Path..., &I::point_to_line_iterations>, "",
     "Gauss-Newton iterations of the point-to-line error (Censi 2008) that polish the "
     "converged pose on the same gate: point-to-point pairs a point with the nearest target "
     "sample, up to half a sample spacing along the wall from the true correspondence (0 = "
     "no polish)", 0, 1000},
    {section, "point_to_point_weight", At<Path..., &I::point_to_point_weight>, "",
     "weight of the point-to-point error in that polish, relative to point-to-line: it holds "
     "the pose along walls, where point-to-line observes nothing", 0, 1e6},
  });
  // clang-format on
}

void AddLoopClosureRows(ParameterRows& rows);
void AddOptimizerRows(ParameterRows& rows);
void AddMapConsistencyRows(ParameterRows& rows);
void AddLocalizationRows(ParameterRows& rows);

}  // namespace slam2d
