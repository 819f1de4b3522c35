// SPDX-License-Identifier: MIT
// The localiser: tracking against a fixed map, global search at the start and when lost.
#include "slam2d/pipeline/localizer.h"

#include <algorithm>
#include <cmath>

#include "slam2d/core/error.h"
#include "slam2d/frontend/kd_tree.h"

namespace slam2d {
namespace {

bool Usable(const IcpResult& r) {
  return r.status == IcpStatus::kConverged || r.status == IcpStatus::kMaxIterations;
}

PointCloud2 MapPoints(const Session& session, double voxel_size) {
  PointCloud2 points = SessionMapPoints(session);
  if (points.empty()) throw Error("the session has no keyframe points: nothing to localise in");
  return voxel_size > 0.0 ? VoxelDownsample(points, voxel_size) : points;
}

}  // namespace

const char* ToString(LocalizationState state) {
  switch (state) {
    case LocalizationState::kLocalized:
      return "localised";
    case LocalizationState::kPoor:
      return "poor match";
    case LocalizationState::kNotLocalized:
      return "not localised";
  }
  return "?";
}

const char* ToString(LocalizationEvent::Kind kind) {
  switch (kind) {
    case LocalizationEvent::Kind::kInitialized:
      return "initialised";
    case LocalizationEvent::Kind::kLost:
      return "lost";
    case LocalizationEvent::Kind::kRelocalized:
      return "relocalised";
  }
  return "?";
}

struct Localizer::Impl {
  enum class Mode { kSearching, kConfirming, kTracking };

  Impl(const Session& session, LocalizerOptions o, PreprocessOptions pre)
      : options(std::move(o)),
        preprocess(pre),
        map(MapPoints(session, options.map_voxel_size), 10, QueryGrid::kBuild),
        normals(map, options.icp.normal_neighbors, options.icp.normal_radius),
        grid(BuildLikelihoodGrid(map.points(), options.global_grid)) {
    Eigen::Vector2d lo = map.points().front(), hi = lo;
    for (const Eigen::Vector2d& p : map.points()) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    center = 0.5 * (lo + hi);
    half_extent = 0.5 * (hi - lo).maxCoeff();
  }

  LocalizerOptions options;
  PreprocessOptions preprocess;
  KdTree2 map;  ///< with a query grid: every scan is matched against it
  TargetNormals normals;
  LikelihoodGrid grid;
  Eigen::Vector2d center;
  double half_extent = 0.0;

  Mode mode = Mode::kSearching;
  std::optional<Pose2> initial;
  std::vector<LocalizedScan> scans;
  std::vector<LocalizationEvent> events;
  std::vector<std::size_t> pending;  ///< scans placed since a global placement, unconfirmed
  std::size_t searches = 0, since_search = 0;
  int poor_run = 0;
  bool ever_localized = false;
  Pose2 T_last;                            ///< the last placed scan's T_map_robot
  std::optional<std::size_t> last_placed;  ///< its index
  bool have_motion = false;
  Pose2 last_motion;  ///< between the last two placed scans
  double last_motion_dt = 0.0;
  Pose2 last_odometry;
  bool last_has_odometry = false;
  double last_timestamp = 0.0;

  GlobalPlacement Place(const PointCloud2& points) const;
  IcpResult Match(const PointCloud2& points, const Pose2& guess) {
    return Align(points, map, guess, options.icp, &normals);
  }
  bool Good(const IcpResult& r) const {
    return Usable(r) && r.inlier_ratio >= options.min_inlier_ratio && r.rmse <= options.max_rmse;
  }
  Pose2 Predict(const LaserScan& scan) const;
  void Placed(std::size_t index, const Pose2& pose, const IcpResult& r, LocalizationState state);
  void AddScan(const LaserScan& scan);
  void Search(std::size_t index, const PointCloud2& points);
  void Confirm(std::size_t index, const PointCloud2& points, const Pose2& guess);
  void Track(std::size_t index, const PointCloud2& points, const Pose2& guess);
};

GlobalPlacement Localizer::Impl::Place(const PointCloud2& points) const {
  GlobalPlacement g;
  if (points.size() < options.icp.min_points) {
    g.message = "too few points";
    return g;
  }
  CorrelativeOptions o;
  o.linear_window = half_extent + 1.0;
  o.angular_window = std::numbers::pi;
  o.angular_step = options.global_angular_step;
  o.min_score = options.global_min_score;
  o.ambiguity_distance = options.ambiguity_distance;
  o.ambiguity_ratio = options.ambiguity_ratio;
  const CorrelativeResult c = MatchCorrelative(points, grid, Pose2(center, 0.0), o);
  g.score = c.score;
  g.ambiguous = c.ambiguous;
  if (!c.found) {
    g.message = c.message.empty() ? "no placement scored enough" : c.message;
    return g;
  }
  g.refined = Align(points, map, c.T_target_source, options.icp);
  g.T_map_robot = g.refined.T_target_source;
  g.found = Good(g.refined);
  if (!g.found) g.message = "the correlative placement did not refine to a good match";
  return g;
}

Pose2 Localizer::Impl::Predict(const LaserScan& scan) const {
  if (scan.has_odometry && last_has_odometry) return last_odometry.between(scan.odometry);
  if (!have_motion) return Pose2();
  // Constant velocity: the last motion over the new time step, on the SE(2) geodesic.
  const double dt = scan.timestamp - last_timestamp;
  double scale = 1.0;
  if (dt > 0.0 && last_motion_dt > 0.0) scale = std::min(dt / last_motion_dt, 4.0);
  return Pose2::Exp(scale * last_motion.Log());
}

void Localizer::Impl::Placed(std::size_t index, const Pose2& pose, const IcpResult& r,
                             LocalizationState state) {
  LocalizedScan& s = scans[index];
  s.state = state;
  s.T_map_robot = pose;
  s.rmse = r.rmse;
  s.inlier_ratio = r.inlier_ratio;
  if (index > 0 && last_placed == index - 1) {
    last_motion = T_last.between(pose);
    last_motion_dt = s.timestamp - scans[index - 1].timestamp;
    have_motion = true;
  }
  T_last = pose;
  last_placed = index;
}

void Localizer::Impl::AddScan(const LaserScan& scan) {
  const std::size_t index = scans.size();
  scans.push_back({scan.timestamp, LocalizationState::kNotLocalized, Pose2(), 0.0, 0.0});
  const PointCloud2 points = Preprocess(scan, preprocess);
  const Pose2 delta = Predict(scan);
  if (mode == Mode::kSearching && initial) {
    T_last = *initial;
    initial.reset();
    pending.clear();
    mode = Mode::kConfirming;
    Confirm(index, points, T_last);
  } else if (mode == Mode::kSearching) {
    Search(index, points);
  } else if (mode == Mode::kConfirming) {
    Confirm(index, points, T_last * delta);
  } else {
    Track(index, points, T_last * delta);
  }
  last_odometry = scan.odometry;
  last_has_odometry = scan.has_odometry;
  last_timestamp = scan.timestamp;
}

void Localizer::Impl::Search(std::size_t index, const PointCloud2& points) {
  have_motion = false;
  if (since_search++ % static_cast<std::size_t>(std::max(1, options.search_every)) != 0) return;
  ++searches;
  const GlobalPlacement g = Place(points);
  if (!g.found || g.ambiguous) return;
  pending.clear();
  Placed(index, g.T_map_robot, g.refined, LocalizationState::kNotLocalized);
  pending.push_back(index);
  mode = Mode::kConfirming;
  if (options.confirm_scans <= 1) Confirm(index, {}, g.T_map_robot);
}

void Localizer::Impl::Confirm(std::size_t index, const PointCloud2& points, const Pose2& guess) {
  if (!pending.empty() && pending.back() != index) {
    const IcpResult r = Match(points, guess);
    if (!Good(r)) {  // the placement does not hold: search again, from this scan
      pending.clear();
      mode = Mode::kSearching;
      since_search = 0;
      Search(index, points);
      return;
    }
    Placed(index, r.T_target_source, r, LocalizationState::kNotLocalized);
    pending.push_back(index);
  } else if (pending.empty()) {  // an initial pose given: its first match must be good
    const IcpResult r = Match(points, guess);
    if (!Good(r)) {
      mode = Mode::kSearching;
      since_search = 0;
      Search(index, points);
      return;
    }
    Placed(index, r.T_target_source, r, LocalizationState::kNotLocalized);
    pending.push_back(index);
  }
  if (static_cast<int>(pending.size()) < options.confirm_scans) return;
  for (std::size_t i : pending) scans[i].state = LocalizationState::kLocalized;
  const LocalizedScan& first = scans[pending.front()];
  events.push_back({ever_localized ? LocalizationEvent::Kind::kRelocalized
                                   : LocalizationEvent::Kind::kInitialized,
                    first.timestamp, first.T_map_robot});
  ever_localized = true;
  pending.clear();
  poor_run = 0;
  mode = Mode::kTracking;
}

void Localizer::Impl::Track(std::size_t index, const PointCloud2& points, const Pose2& guess) {
  IcpResult r;
  if (points.size() >= options.icp.min_points) r = Match(points, guess);
  if (Good(r)) {
    Placed(index, r.T_target_source, r, LocalizationState::kLocalized);
    poor_run = 0;
    return;
  }
  Placed(index, guess, r, LocalizationState::kPoor);
  if (++poor_run < options.lost_after) return;
  // Lost: the poor run's placements by the motion prior are not trusted either.
  const std::size_t first = index + 1 - static_cast<std::size_t>(poor_run);
  const Pose2 last_good = first > 0 ? scans[first - 1].T_map_robot : guess;
  for (std::size_t i = first; i <= index; ++i) scans[i].state = LocalizationState::kNotLocalized;
  events.push_back({LocalizationEvent::Kind::kLost, scans[first].timestamp, last_good});
  poor_run = 0;
  mode = Mode::kSearching;
  since_search = 0;
}

Localizer::Localizer(const Session& session, LocalizerOptions options,
                     PreprocessOptions preprocess)
    : impl_(std::make_unique<Impl>(session, std::move(options), preprocess)) {}
Localizer::~Localizer() = default;
void Localizer::Restart() {
  Impl& m = *impl_;
  m.mode = Impl::Mode::kSearching;
  m.initial.reset();
  m.scans.clear();
  m.events.clear();
  m.pending.clear();
  m.searches = m.since_search = 0;
  m.poor_run = 0;
  m.ever_localized = m.have_motion = m.last_has_odometry = false;
  m.last_placed.reset();
}
void Localizer::SetInitialPose(const Pose2& T_map_robot) { impl_->initial = T_map_robot; }
void Localizer::AddScan(const LaserScan& scan) { impl_->AddScan(scan); }
const std::vector<LocalizedScan>& Localizer::scans() const { return impl_->scans; }
const std::vector<LocalizationEvent>& Localizer::events() const { return impl_->events; }
std::size_t Localizer::global_searches() const { return impl_->searches; }
GlobalPlacement Localizer::PlaceGlobally(const LaserScan& scan) const {
  return impl_->Place(Preprocess(scan, impl_->preprocess));
}

GlobalPlacement Localizer::PlacePointsGlobally(const PointCloud2& points) const {
  return impl_->Place(points);
}

}  // namespace slam2d
