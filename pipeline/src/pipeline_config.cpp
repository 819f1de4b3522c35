// SPDX-License-Identifier: MIT
// The pipeline's defaults, in a file of their own: it needs only headers, so the config
// fuzzer compiles it without linking the pipeline's libraries.
#include "slam2d/pipeline/pipeline_config.h"

namespace slam2d {

PipelineConfig DefaultPipelineConfig() {
  PipelineConfig c;
  c.preprocess.min_range = 0.1;
  c.preprocess.max_range = 30.0;
  c.preprocess.voxel_size = 0.05;
  c.tracking_icp.max_correspondence_distance = 0.5;
  c.tracking_icp.degeneracy_ratio = 50.0;
  c.loop_icp = c.tracking_icp;
  c.loop_icp.max_correspondence_distance = 0.6;
  c.loop_icp.max_iterations = 40;
  c.loop_icp.degeneracy_ratio = 25.0;
  // Tracking polishes each converged match on the point-to-line error. Ten draws of the keyframe
  // threshold (bench/RESULTS.md): Intel relations 0.0186 -> 0.0157 m, rotation 0.29 -> 0.23
  // deg; office 0.0155 -> 0.0082 m; building 0.018 -> 0.013 m; corridor 0.058 -> 0.049 m
  // (ATE 0.160 -> 0.176 m on one set of five, 0.202 -> 0.190 on the other); ACES no worse.
  c.tracking_icp.point_to_line_iterations = 10;
  c.tracking_icp.point_to_point_weight = 0.3;
  // Loop closures too, since their ambiguous matches are rejected beyond half the alias period
  // (alone, the polish let the building world's identical rooms in: 0.077 m over five draws).
  // Fifteen draws, the mean (bench/RESULTS.md): Intel 0.0157 -> 0.0151 m, ACES 0.0420 ->
  // 0.0408 m, office 0.0081 -> 0.0070 m, corridor 0.0501 -> 0.0476 m, building 0.0132 ->
  // 0.0124 m.
  c.loop_icp.point_to_line_iterations = 10;
  c.loop_icp.point_to_point_weight = 0.3;
  c.optimizer.solver = Solver::kGaussNewton;
  c.optimizer.max_iterations = 6;
  c.optimizer.relative_chi2_tolerance = 1e-5;
  c.optimizer.step_tolerance = 1e-5;
  return c;
}

}  // namespace slam2d
