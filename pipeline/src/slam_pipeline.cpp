// SPDX-License-Identifier: MIT
// The pipeline wires its stages: input checks, tracking against the local map, keyframes
// and the back end, loop closure, and the refinement after the online pass.
#include "slam2d/pipeline/slam_pipeline.h"

#include <chrono>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "input_monitor.h"
#include "keyframe_graph.h"
#include "local_map.h"
#include "loop_closer.h"
#include "loop_repair.h"
#include "refiner.h"
#include "slam2d/core/error.h"
#include "slam2d/frontend/preprocess.h"
#include "tracker.h"

namespace slam2d {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

bool IsKeyframe(const Pose2& since_keyframe, const KeyframeOptions& options) {
  return since_keyframe.translation().norm() >= options.min_translation ||
         std::abs(since_keyframe.theta()) >= options.min_rotation;
}

/// `to` = `from` for a list that only ever grows: copied only when it has grown, so that
/// asking for the stats after every scan costs nothing per scan.
template <typename T>
void CopyGrown(const std::vector<T>& from, std::vector<T>& to) {
  if (to.size() != from.size()) to.assign(from.begin(), from.end());
}

/// Where a scan sits: relative to the keyframe it was tracked after.
struct ScanPlacement {
  double timestamp = 0.0;
  std::size_t keyframe = 0;  ///< keyframe index
  Pose2 T_kf_scan;
};

/// Wall time per stage, s.
struct StageTimes {
  double preprocess = 0.0, tracking = 0.0, loop_search = 0.0, optimize = 0.0;
  double final_optimize = 0.0, final_refinement = 0.0;
  double map_check = 0.0;
  std::vector<double> optimization_ms;  ///< each re-optimisation on a loop closure
};

}  // namespace

struct SlamPipeline::Impl {
  explicit Impl(PipelineConfig c)
      : config(std::move(c)),
        input(config.input),
        tracker(config),
        local_map(config),
        graph(config),
        closer(config) {}

  PipelineConfig config;
  pipeline::InputMonitor input;
  pipeline::Tracker tracker;
  pipeline::LocalMap local_map;
  pipeline::KeyframeGraph graph;
  pipeline::LoopCloser closer;
  pipeline::Warnings warnings;
  PipelineObserver* observer = nullptr;
  std::vector<ScanPlacement> scans;               ///< one per scan given
  std::vector<std::size_t> pending_before_start;  ///< scans before the first usable one
  bool started = false;
  std::optional<Pose2> resume_pose;  ///< where the first usable scan starts (Resume)
  bool chain_by_odometry = true;  ///< every scan since the newest keyframe predicted by odometry
  StageTimes times;
  std::size_t refined = 0, refined_degenerate = 0, refined_rejected_free_space = 0;
  std::size_t repaired = 0, repair_searched = 0, repair_outliers = 0, repair_rejected = 0;
  MapConsistency consistency;
  mutable PipelineStats stats;

  void AddScan(const LaserScan& scan);
  /// The first scan with enough points starts the map: the first keyframe, at its odometry.
  void Start(std::size_t index, const LaserScan& scan, PointCloud2 points, bool enough);
  void AddKeyframe(std::size_t index, const LaserScan& scan, pipeline::TrackedScan tracked);
  void SearchLoopClosures();
  void Reoptimize();
  void WarnAbout(pipeline::TrackingOutcome outcome);
  void Finish();
  /// The dense refinement (pipeline::RefineClosures), then an optimisation with `o` if it
  /// added closures.
  void Refine(const OptimizerOptions& o);
  /// The check of the final map against its keyframes' scans (MapConsistencyOptions).
  void CheckMap();
  /// Closes the loops the map check found missed (pipeline::RepairMissedLoops), then refines,
  /// optimises with `o` and checks again; false when it found nothing to add.
  bool RepairMissedLoops(const OptimizerOptions& o);
  const PipelineStats& Stats() const;
};

/// Rounds of RepairMissedLoops at most: each may reveal another missed loop's contradiction.
constexpr int kRepairRounds = 3;

void SlamPipeline::Impl::AddScan(const LaserScan& scan) {
  const std::size_t index = scans.size();
  input.CheckScan(scan, warnings);
  auto t0 = Clock::now();
  PointCloud2 points = Preprocess(scan, config.preprocess);
  times.preprocess += Seconds(t0);
  const bool enough =
      input.CheckPoints(scan, points.size(), config.tracking_icp.min_points, warnings);
  if (!started) {
    Start(index, scan, std::move(points), enough);
    return;
  }
  t0 = Clock::now();
  const double time = scan.timestamp - input.counts().first_timestamp;
  pipeline::TrackedScan tracked =
      tracker.Track(scan, std::move(points), enough, local_map, time, observer);
  times.tracking += Seconds(t0);
  WarnAbout(tracked.outcome);
  chain_by_odometry = chain_by_odometry && tracked.by_odometry;
  if (!tracked.by_odometry && config.motion_prior.source == MotionPrior::kAuto) {
    warnings.Add("the log has no odometry: each scan's motion is predicted by constant velocity "
                 "from the previous matches");
  }
  if (enough && IsKeyframe(graph.pose(graph.newest()).between(tracked.T_world), config.keyframes)) {
    AddKeyframe(index, scan, std::move(tracked));
    local_map.Rebuild(graph);
    SearchLoopClosures();
  }
  const std::size_t kf = graph.newest();
  scans.push_back({scan.timestamp, kf, graph.pose(kf).between(tracker.pose())});
}

void SlamPipeline::Impl::Start(std::size_t index, const LaserScan& scan, PointCloud2 points,
                               bool enough) {
  if (!enough) {  // wait for a usable first scan; place this one at its odometry
    scans.push_back({scan.timestamp, 0, Pose2()});
    pending_before_start.push_back(index);
    tracker.SkipBeforeStart(scan);
    return;
  }
  started = true;
  if (resume_pose) {
    tracker.Start(scan, *resume_pose);
  } else {
    tracker.Start(scan);
  }
  pipeline::TrackedScan first;
  first.T_world = tracker.pose();
  first.points = std::move(points);
  AddKeyframe(index, scan, std::move(first));
  local_map.Rebuild(graph);
  // Placed at the first keyframe (this run's: a resumed session's come before it).
  const std::size_t kf = graph.newest();
  for (std::size_t i : pending_before_start) scans[i].keyframe = kf;
  scans.push_back({scan.timestamp, kf, Pose2()});
  if (resume_pose) SearchLoopClosures();  // the session's keyframes around the start
}

void SlamPipeline::Impl::AddKeyframe(std::size_t index, const LaserScan& scan,
                                     pipeline::TrackedScan tracked) {
  graph.Add({index, scan.timestamp, tracked.T_world, std::move(tracked.points),
             std::move(tracked.moved_points),
             MakeRangeView(scan, std::numeric_limits<double>::infinity()), tracker.path_distance(),
             tracked.match_information, chain_by_odometry});
  chain_by_odometry = true;
}

void SlamPipeline::Impl::SearchLoopClosures() {
  if (!config.loop_closure.enabled || graph.size() < 2) return;
  const auto t0 = Clock::now();
  const bool accepted = closer.Search(graph, input.counts().first_timestamp, observer);
  times.loop_search += Seconds(t0);
  if (accepted) Reoptimize();
}

void SlamPipeline::Impl::Reoptimize() {
  const auto t0 = Clock::now();
  const std::size_t cur = graph.newest();
  const Pose2 before = graph.pose(cur);
  graph.Reoptimize();
  const double ms = 1e3 * Seconds(t0);
  times.optimization_ms.push_back(ms);
  times.optimize += ms * 1e-3;
  // Move the tracking frame with the newest keyframe and rebuild the local map.
  tracker.Follow(before, graph.pose(cur));
  local_map.Rebuild(graph);
}

void SlamPipeline::Impl::WarnAbout(pipeline::TrackingOutcome outcome) {
  if (outcome == pipeline::TrackingOutcome::kPoorContradicted) {
    warnings.Add(
        "some tracking matches stayed poor and contradicted odometry (placed by odometry)");
  } else if (outcome == pipeline::TrackingOutcome::kMatchFailed) {
    warnings.Add("tracking ICP failed on some scans (placed by odometry)");
  }
}

void SlamPipeline::Impl::Finish() {
  if (!started) throw Error("no scan with enough valid points: nothing to map");
  auto t0 = Clock::now();
  // The final optimisation starts from the closed-loop estimate, where a false closure is
  // the one edge left with a large error: the kernel turns it down.
  const LoopClosureOptions& lc = config.loop_closure;
  OptimizerOptions o = config.optimizer;
  o.SetKernel(EdgeKind::kLoopClosure, lc.kernel);
  o.solver = Solver::kLevenbergMarquardt;
  o.max_iterations = config.final_iterations;
  o.relative_chi2_tolerance = 1e-9;
  o.step_tolerance = 1e-9;
  graph.Optimize(o);
  times.final_optimize = Seconds(t0);
  if (lc.enabled && lc.refine_radius > 0.0) Refine(o);
  CheckMap();
  // A repaired loop can bring another place's passes close enough to show their contradiction.
  for (int round = 0; round < kRepairRounds && lc.enabled && lc.repair &&
                      config.map_consistency.enabled && !consistency.regions.empty();
       ++round) {
    if (!RepairMissedLoops(o)) break;
  }
}

bool SlamPipeline::Impl::RepairMissedLoops(const OptimizerOptions& o) {
  const LoopClosureOptions& lc = config.loop_closure;
  auto t0 = Clock::now();
  const pipeline::LoopRepair repair = pipeline::RepairMissedLoops(graph, consistency, config, o);
  repair_searched += repair.searched;
  repair_outliers += repair.rejected_as_outliers;
  repair_rejected += repair.rejected_by_map_check;
  repaired += repair.closures.size();
  for (const pipeline::RefinedClosure& r : repair.closures) graph.AddLoopClosure(r.edge, r.closure);
  times.final_refinement += Seconds(t0);
  if (repair.closures.empty()) return false;
  t0 = Clock::now();
  graph.Optimize(config.optimizer);  // as online first (RepairMissedLoops says why)
  graph.Optimize(o);
  times.final_optimize += Seconds(t0);
  // The passes now lie together: the refinement finds their closures by ICP alone.
  if (lc.refine_radius > 0.0) Refine(o);
  CheckMap();
  return true;
}

void SlamPipeline::Impl::Refine(const OptimizerOptions& o) {
  auto t0 = Clock::now();
  const pipeline::Refinement found = pipeline::RefineClosures(
      graph, config.loop_closure, config.loop_icp, config.match_noise, config.local_map.voxel_size);
  for (const pipeline::RefinedClosure& r : found.closures) {
    graph.AddLoopClosure(r.edge, r.closure);
    refined_degenerate += r.degenerate;
  }
  refined += found.closures.size();
  refined_rejected_free_space += found.rejected_free_space;
  times.final_refinement += Seconds(t0);
  if (found.closures.empty()) return;
  t0 = Clock::now();
  graph.Optimize(o);
  times.final_optimize += Seconds(t0);
}

void SlamPipeline::Impl::CheckMap() {
  if (!config.map_consistency.enabled) return;
  const auto t0 = Clock::now();
  std::vector<Pose2> poses;
  poses.reserve(graph.size());
  for (std::size_t k = 0; k < graph.size(); ++k) poses.push_back(graph.pose(k));
  consistency = pipeline::CheckKeyframes(graph, poses, config.map_consistency);
  times.map_check += Seconds(t0);
}

const PipelineStats& SlamPipeline::Impl::Stats() const {
  const pipeline::InputCounts& in = input.counts();
  const pipeline::TrackingCounts& tr = tracker.counts();
  const pipeline::LoopClosureCounts& lc = closer.counts();
  PipelineStats& s = stats;
  s.scans = in.scans;
  s.keyframes = graph.size();
  s.tracking_icp_failures = tr.icp_failures;
  s.tracking_researched = tr.researched;
  s.tracking_recovered = tr.recovered;
  s.tracking_poor_placed_by_odometry = tr.poor_placed_by_odometry;
  s.moved_points = tr.moved_points;
  s.tracking_polished_again = tr.polished_again;
  s.degenerate_matches = tr.degenerate_matches;
  s.tracking_constant_velocity = tr.constant_velocity;
  s.empty_scans = in.empty_scans;
  s.sparse_scans = in.sparse_scans;
  s.timestamps_backwards = in.timestamps_backwards;
  s.beam_count_changes = in.beam_count_changes;
  s.time_gaps = in.time_gaps;
  s.longest_time_gap = in.longest_time_gap;
  s.loop_candidates = lc.candidates;
  s.loop_closures = lc.accepted;
  s.loop_rejected_icp = lc.rejected_icp;
  s.loop_rejected_degenerate = lc.rejected_degenerate;
  s.loop_degenerate_partial = lc.degenerate_partial;
  s.loop_ambiguous_partial = lc.ambiguous_partial;
  s.loop_rejected_alias = lc.rejected_alias;
  s.loop_rejected_outside_window = lc.rejected_outside_window;
  s.loop_rejected_context = lc.rejected_context;
  s.loop_rejected_gate = lc.rejected_gate;
  s.loop_rejected_free_space = lc.rejected_free_space;
  s.loop_chain_gated = lc.chain_gated;
  s.loop_beyond_fixed_caps = lc.beyond_fixed_caps;
  CopyGrown(lc.radii, s.loop_search_radii);
  CopyGrown(lc.linear_windows, s.loop_linear_windows);
  s.refined_closures = refined;
  s.refined_degenerate_partial = refined_degenerate;
  s.refined_rejected_free_space = refined_rejected_free_space;
  s.repair_closures = repaired;
  s.repair_searched = repair_searched;
  s.repair_rejected_as_outliers = repair_outliers;
  s.repair_rejected_by_map_check = repair_rejected;
  s.optimizations = times.optimization_ms.size();
  CopyGrown(times.optimization_ms, s.optimization_ms);
  s.preprocess_s = times.preprocess;
  s.tracking_s = times.tracking;
  s.loop_search_s = times.loop_search;
  s.optimize_s = times.optimize;
  s.final_optimize_s = times.final_optimize;
  s.final_refinement_s = times.final_refinement;
  s.map_check_s = times.map_check;
  s.first_timestamp = in.first_timestamp;
  s.last_timestamp = in.last_timestamp;
  CopyGrown(warnings.list(), s.warnings);
  return s;
}

SlamPipeline::SlamPipeline(PipelineConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {}
SlamPipeline::~SlamPipeline() = default;
void SlamPipeline::SetObserver(PipelineObserver* observer) { impl_->observer = observer; }
void SlamPipeline::AddScan(const LaserScan& scan) { impl_->AddScan(scan); }
void SlamPipeline::Finish() { impl_->Finish(); }

Trajectory SlamPipeline::trajectory() const {
  Trajectory t;
  t.reserve(impl_->scans.size());
  for (const ScanPlacement& s : impl_->scans) {
    t.push_back({s.timestamp, impl_->graph.pose(s.keyframe) * s.T_kf_scan});
  }
  return t;
}

const PoseGraph& SlamPipeline::graph() const { return impl_->graph.graph(); }
const std::vector<LoopClosure>& SlamPipeline::loop_closures() const {
  return impl_->graph.closures();
}
const PipelineStats& SlamPipeline::stats() const { return impl_->Stats(); }
const MapConsistency& SlamPipeline::map_consistency() const { return impl_->consistency; }
std::size_t SlamPipeline::keyframe_scan_index(std::size_t node_index) const {
  if (node_index >= impl_->graph.size()) throw std::out_of_range("keyframe_scan_index");
  return impl_->graph[node_index].scan_index;
}

void SlamPipeline::Resume(Session session, const Pose2& T_map_robot,
                          const Eigen::Matrix3d& start_cov) {
  Impl& m = *impl_;
  if (!m.scans.empty()) throw Error("SlamPipeline::Resume after the first scan");
  m.graph.Resume(std::move(session), start_cov);
  m.resume_pose = T_map_robot;
}

Eigen::Matrix3d SlamPipeline::DefaultResumeCovariance() {
  const double sxy = 0.05, sth = 1.0 * std::numbers::pi / 180.0;
  return Eigen::Vector3d(sxy * sxy, sxy * sxy, sth * sth).asDiagonal();
}

std::size_t SlamPipeline::resumed_keyframes() const { return impl_->graph.first_of_run(); }

const RangeView& SlamPipeline::keyframe_view(std::size_t node_index) const {
  if (node_index >= impl_->graph.size()) throw std::out_of_range("keyframe_view");
  return impl_->graph[node_index].view;
}

Session SlamPipeline::MakeSession() const {
  const pipeline::KeyframeGraph& g = impl_->graph;
  Session s;
  s.keyframes.reserve(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    const pipeline::Keyframe& f = g[k];
    s.keyframes.push_back({f.id, f.scan_index, f.timestamp, g.pose(k), f.path_distance, f.points,
                           f.moved_points, f.view, f.edge_cov});
  }
  s.edges = g.graph().edges();
  s.fixed = g.graph().fixed();
  return s;
}

}  // namespace slam2d
