// SPDX-License-Identifier: MIT
// Point-to-point ICP in SE(2) with a point-to-line (Censi-style) information matrix.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "slam2d/core/pose2.h"
#include "slam2d/frontend/kd_tree.h"
#include "slam2d/frontend/point_cloud.h"

namespace slam2d {

/// Weights of the robust kernel applied to point-to-point residual norms r (m), scale c (m).
enum class IcpKernel {
  kNone,    ///< w = 1
  kHuber,   ///< w = min(1, c / r)
  kCauchy,  ///< w = 1 / (1 + (r / c)^2)
};

struct IcpOptions {
  int max_iterations = 30;
  /// Initial correspondence gate (m). After each iteration the gate becomes
  /// clamp(gate_rmse_factor * rmse, min_correspondence_distance, gate): it only shrinks.
  double max_correspondence_distance = 0.5;
  double min_correspondence_distance = 0.1;  ///< m
  double gate_rmse_factor = 4.0;
  /// Keep only this fraction of the gated correspondences, the closest ones (1 = no trimming).
  double trim_fraction = 1.0;
  IcpKernel kernel = IcpKernel::kHuber;
  double kernel_scale = 0.3;  ///< m (mild: acts while the gate is still wide)
  /// Converged when one update moves less than both of these...
  double translation_epsilon = 1e-4;  ///< m
  double rotation_epsilon = 1e-4;     ///< rad
  /// ...or when the inlier MSE changes by less than this fraction between iterations.
  double relative_error_epsilon = 1e-4;
  std::size_t min_points = 10;           ///< fewer source or target points: failure
  std::size_t min_correspondences = 10;  ///< fewer inliers in any iteration: failure
  /// A converged match with fewer inliers than this fraction of the source points is reported
  /// as kLowOverlap (converged = false); 0 disables the check.
  double min_inlier_ratio = 0.3;
  /// Target neighbours used to fit the line (normal) at a matched target point for the
  /// information matrix; neighbours farther than normal_radius (m) are ignored.
  std::size_t normal_neighbors = 6;
  double normal_radius = 0.3;
  /// Floor of the residual standard deviation (m) that scales the information, so that a
  /// noise-free match does not claim unbounded certainty.
  double min_residual_std = 0.005;
  /// The match counts as degenerate when the marginal translation information's eigenvalue
  /// ratio exceeds this (see Degeneracy).
  double degeneracy_ratio = 25.0;
  /// After the point-to-point iterations converge, at most this many Gauss-Newton iterations
  /// of the point-to-line error (Censi 2008) on the same correspondence gate polish the pose
  /// (0 = pure point-to-point). Point-to-point pairs a source point with the nearest target
  /// sample, which lies up to half the sample spacing along the wall from the true
  /// correspondence; point-to-line measures only the distance across the wall.
  int point_to_line_iterations = 0;
  /// Weight of the point-to-point error in that polish, relative to the point-to-line error:
  /// along a wall (a corridor's axis) point-to-line observes nothing, and this keeps the
  /// point-to-point answer there instead of letting the pose slide.
  double point_to_point_weight = 0.3;
};

/// What the information matrix says about the match's weakest direction.
struct Degeneracy {
  double min_eigenvalue = 0.0;  ///< of the 3x3 information (mixed units m^-2, m^-1 rad^-1, rad^-2)
  double max_eigenvalue = 0.0;
  double condition_number = 0.0;  ///< max / min eigenvalue of the 3x3 information (inf if singular)
  Eigen::Vector3d weakest_direction = Eigen::Vector3d::Zero();  ///< unit eigenvector [x, y, theta]
  /// Marginal translation information S = O_tt - O_tth O_thth^-1 O_tht (heading eliminated):
  /// its weakest unit direction in the source frame, 1/sqrt(min eigenvalue) (m) and
  /// max/min eigenvalue ratio. In a corridor the weakest direction is the corridor axis.
  Eigen::Vector2d weakest_translation = Eigen::Vector2d::Zero();
  double weakest_translation_std = 0.0;  ///< m
  double translation_ratio = 0.0;
  bool degenerate = false;  ///< translation_ratio > IcpOptions::degeneracy_ratio (or singular)
};

enum class IcpStatus {
  kConverged,
  kMaxIterations,          ///< pose usable but not converged
  kLowOverlap,             ///< converged, inlier ratio below IcpOptions::min_inlier_ratio
  kTooFewPoints,           ///< source or target below IcpOptions::min_points
  kTooFewCorrespondences,  ///< gate left too few pairs (guess far off, or no overlap)
  kInvalidGuess,           ///< non-finite initial guess or options
};
const char* ToString(IcpStatus status);

struct IcpResult {
  /// Maps source points into the target frame: p_target = T_target_source * p_source.
  /// On failure before the first iteration it is the guess.
  Pose2 T_target_source;
  IcpStatus status = IcpStatus::kInvalidGuess;
  bool converged = false;  ///< status == kConverged
  std::string message;     ///< why it failed; empty on success
  int iterations = 0;
  std::size_t inliers = 0;    ///< correspondences used in the last iteration
  double inlier_ratio = 0.0;  ///< inliers / source points
  double rmse = 0.0;          ///< m, point-to-point RMSE of the inliers at the final pose
  double final_gate = 0.0;    ///< m, correspondence gate of the last iteration
  /// Inverse covariance of T_target_source for a right perturbation
  /// T_target_source * Exp([dx, dy, dtheta]) (source frame, order x, y, theta): the one g2o's
  /// e = t2v(Z^-1 X_i^-1 X_j) uses. Point-to-line Gauss-Newton Hessian
  /// H = sum J^T J, J = [n_s^T, p x n_s] (n_s: target normal rotated into the source frame),
  /// divided by the point-to-line residual variance (Censi 2007, "An accurate closed-form
  /// estimate of ICP's covariance", the Hessian term). Zero when no normal could be fitted.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  Degeneracy degeneracy;
};

std::ostream& operator<<(std::ostream& os, const IcpResult& result);

/// One source-target pair: indices into the source cloud and KdTree2::points().
struct Correspondence {
  std::uint32_t source = 0;
  std::uint32_t target = 0;
  double distance_sq = 0.0;  ///< m^2, between T_target_source * source and target
};

/// Nearest target point of each transformed source point, strictly within max_distance (m).
std::vector<Correspondence> FindCorrespondences(const PointCloud2& source, const KdTree2& target,
                                                const Pose2& T_target_source, double max_distance);

/// FindCorrespondences over the iterations of one match, with the same result, searching
/// again only where the answer can have changed. Each search keeps the source point's few
/// nearest target points and a reach: every other target point lies at least that far from
/// the query (the farthest kept one's distance, or the search's gate when fewer were found).
/// After the source point has moved by delta since, no other point lies closer than
/// reach - delta (triangle inequality): while the nearest of the kept ones is closer than
/// that, it is the nearest of all, and while reach - delta is at least the gate, nothing else
/// lies within the gate.
class CorrespondenceSearch {
 public:
  CorrespondenceSearch(const PointCloud2& source, const KdTree2& target);
  /// The same pairs, in the same order, as FindCorrespondences(source, target, T, max_distance).
  std::vector<Correspondence> Find(const Pose2& T_target_source, double max_distance);
  std::size_t searches() const { return searches_; }  ///< KD-tree queries made so far
  /// Whether this search is over `source` and `target` (the same objects).
  bool Serves(const PointCloud2& source, const KdTree2& target) const;
  /// Serves `kept` from now on: the source points whose `dropped` flag is 0, in order (what
  /// was found for them stays known). `dropped` has one flag per point of the old source.
  void KeepOnly(const PointCloud2& kept, std::span<const std::uint8_t> dropped);
  /// `shared` when it serves `source` and `target`, else a fresh search made in `own`.
  static CorrespondenceSearch& SharedOrOwn(CorrespondenceSearch* shared,
                                           std::optional<CorrespondenceSearch>& own,
                                           const PointCloud2& source, const KdTree2& target);

 private:
  static constexpr std::size_t kKept = 3;  ///< nearest target points kept per source point
  struct Entry {
    Eigen::Vector2d query = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
    double reach = 0.0;  ///< m; no target point but the kept ones lies closer to `query`
    std::uint32_t count = 0;
    std::array<std::uint32_t, kKept> kept{};  ///< nearest first
  };
  const PointCloud2* source_;
  const KdTree2* target_;
  std::vector<Entry> cache_;
  std::size_t searches_ = 0;
};

/// Keeps the ceil(fraction * n) closest pairs (all when fraction >= 1), in no particular order.
std::vector<Correspondence> TrimCorrespondences(std::vector<Correspondence> pairs, double fraction);

/// Robust-kernel weight of a residual norm r (m).
double KernelWeight(IcpKernel kernel, double scale, double r);

/// Weighted first and second moments of the pairs (q = T_target_source * p_source, y = target).
struct PairMoments {
  double weight = 0.0;
  Eigen::Vector2d mean_source = Eigen::Vector2d::Zero();  ///< weighted mean of q (target frame)
  Eigen::Vector2d mean_target = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cross = Eigen::Matrix2d::Zero();  ///< sum w (q - mean_q)(y - mean_y)^T
};
PairMoments AccumulatePairs(const PointCloud2& source, const PointCloud2& target,
                            const Pose2& T_target_source, const std::vector<Correspondence>& pairs,
                            IcpKernel kernel, double kernel_scale);

/// Closed-form minimiser of sum w |dT q - y|^2 over dT in SE(2) (2-D Kabsch/Umeyama):
/// theta = atan2(C01 - C10, C00 + C11), t = mean_y - R mean_q. Update: T <- dT * T.
Pose2 SolveRigid(const PairMoments& moments);

/// Unit normal of the line fitted (PCA) to the target neighbours of point `index`, or zero
/// when fewer than 3 neighbours lie within `radius` (m) or they do not look like a line.
Eigen::Vector2d EstimateNormal(const KdTree2& target, std::size_t index, std::size_t neighbors,
                               double radius);

/// A target's normals (EstimateNormal with one neighbourhood), fitted on first use and kept:
/// the matches against one target share them (tracking matches every scan between two
/// keyframes against the same local map). It refers to the tree, which must outlive it.
class TargetNormals {
 public:
  TargetNormals(const KdTree2& target, std::size_t neighbors, double radius);
  /// The normal at target point `index` (zero where no line fits).
  const Eigen::Vector2d& operator[](std::size_t index);
  /// Whether these are `target`'s normals with the options' neighbourhood.
  bool Serves(const KdTree2& target, const IcpOptions& options) const;
  /// `shared` when it serves `target` and the options, else a fresh set made in `own`.
  static TargetNormals& SharedOrOwn(TargetNormals* shared, std::optional<TargetNormals>& own,
                                    const KdTree2& target, const IcpOptions& options);

 private:
  const KdTree2* target_;
  std::size_t neighbors_;
  double radius_;
  std::vector<Eigen::Vector2d> normals_;
  std::vector<char> fitted_;
};

/// Point-to-line information of the match (see IcpResult::information).
Eigen::Matrix3d PointToLineInformation(const PointCloud2& source, const KdTree2& target,
                                       const Pose2& T_target_source,
                                       const std::vector<Correspondence>& pairs,
                                       const IcpOptions& options);
/// The same with the target's normals from (and into) `normals`.
Eigen::Matrix3d PointToLineInformation(const PointCloud2& source, const KdTree2& target,
                                       const Pose2& T_target_source,
                                       const std::vector<Correspondence>& pairs,
                                       const IcpOptions& options, TargetNormals& normals);

/// Eigen-analysis of an information matrix (see Degeneracy).
Degeneracy AnalyzeDegeneracy(const Eigen::Matrix3d& information, double degeneracy_ratio);

/// Gauss-Newton on sum w [(n . e)^2 + point_to_point_weight |e|^2], e = T p - y, from T (the
/// pairs' target normals from EstimateNormal; pairs without one are skipped; w the kernel's
/// weight of |n . e|), re-pairing within `gate` each iteration, at most `iterations` times;
/// stops on a step below the options' epsilons. Returns T unchanged when fewer than
/// min_correspondences pairs have a normal. `normals` and `search` (over this source and
/// target) may carry what an earlier match against the target already found.
Pose2 RefinePointToLine(const PointCloud2& source, const KdTree2& target, const Pose2& T,
                        double gate, int iterations, const IcpOptions& options,
                        TargetNormals* normals = nullptr, CorrespondenceSearch* search = nullptr);

/// `match` (a converged Align of `source` against `target` with `options`) polished again on
/// the point-to-line error from its pose and final gate, with another point-to-point weight,
/// and scored at the new pose (inliers, RMSE, information, degeneracy); the same pose as
/// Align with that weight would reach from the same basin. A lighter weight keeps less of
/// point-to-point's pull towards the target's samples (along a wall seen at a grazing angle
/// they lie a sample spacing behind the true correspondence). A match that did not converge,
/// options without a polish, or too few pairs at the new pose: `match` unchanged.
IcpResult PolishAgain(const PointCloud2& source, const KdTree2& target, const IcpResult& match,
                      double point_to_point_weight, const IcpOptions& options,
                      TargetNormals* normals = nullptr, CorrespondenceSearch* search = nullptr);

/// Point-to-point ICP from `guess` (T_target_source). `target` is built once per target scan
/// and may be shared by many calls. No state is kept between calls, except the target's
/// normals in `normals` when given (they must serve `target` and the options' neighbourhood;
/// otherwise they are not used), and what `search` already found when it is over this source and
/// target (e.g. from an earlier match of the same scan; otherwise it is not used); the result
/// is the same with or without them.
IcpResult Align(const PointCloud2& source, const KdTree2& target, const Pose2& guess,
                const IcpOptions& options = {}, TargetNormals* normals = nullptr,
                CorrespondenceSearch* search = nullptr);

}  // namespace slam2d
