// SPDX-License-Identifier: MIT
// slam2d_bench_icp [intel.clf.gz] [pairs]: slam2d's ICP vs pcl::IterativeClosestPoint on the
// same points and guesses: consecutive Intel scans (odometry guess; forward/backward
// consistency) and simulated pairs with known truth (perturbed guesses; success rate), plus the
// correlative matcher's timing. Single thread; times include building the target KD-tree.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "pcl_icp.h"
#include "pcl_voxel_grid.h"
#include "room_world.h"
#include "slam2d/core/carmen.h"
#include "slam2d/frontend/correlative_matcher.h"
#include "slam2d/frontend/icp.h"
#include "slam2d/frontend/preprocess.h"

#include "../common/bench_main.h"

namespace slam2d::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kDeg = std::numbers::pi / 180.0;

double ThreadCpuMicros() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// Wall time (what a caller waits, inflated when the machine is loaded) and this thread's CPU
/// time (user + system; robust to load, but blind to time spent blocked, e.g. on futexes).
struct Stats {
  std::vector<double> us, cpu_us;
  double Quantile(double q) const { return bench::Quantile(us, q); }
  double CpuQuantile(double q) const { return bench::Quantile(cpu_us, q); }
};

template <class F>
auto Timed(Stats& stats, F&& f) {
  const double c0 = ThreadCpuMicros();
  const auto t0 = Clock::now();
  auto out = f();
  stats.us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  stats.cpu_us.push_back(ThreadCpuMicros() - c0);
  return out;
}

struct Pair {
  PointCloud2 target, source;
  Pose2 guess;  // T_target_source
  Pose2 truth;  // simulated only
};

struct Method {
  std::string name;
  Stats time;
  int converged = 0, success = 0, consistent = 0, runs = 0;
  std::vector<double> consistency_cm;
  std::vector<double> error_mm;  ///< simulated: translation error of converged matches
};

bool Consistent(const Pose2& forward, const Pose2& backward, double* err_cm) {
  const Pose2 loop = forward * backward;
  *err_cm = loop.translation().norm() * 100.0;
  return loop.translation().norm() < 0.01 && std::abs(loop.theta()) < 0.25 * kDeg;
}

bool Success(const Pose2& estimate, const Pose2& truth) {
  const Pose2 e = truth.between(estimate);
  return e.translation().norm() < 0.05 && std::abs(e.theta()) < 1.0 * kDeg;
}

std::vector<Pair> IntelPairs(const std::string& path, std::size_t count,
                             const PreprocessOptions& pre) {
  CarmenReader reader(path);
  std::vector<Pair> pairs;
  LaserScan previous;
  bool have_previous = false;
  while (pairs.size() < count) {
    auto record = reader.Next();
    if (!record) break;
    auto* scan = std::get_if<LaserScan>(&*record);
    if (scan == nullptr) continue;
    if (have_previous) {
      pairs.push_back({Preprocess(previous, pre),
                       Preprocess(*scan, pre),
                       previous.odometry.between(scan->odometry),
                       {}});
    }
    previous = std::move(*scan);
    have_previous = true;
  }
  return pairs;
}

bool Free(const Eigen::Vector2d& p) {
  const auto in = [&](double x0, double y0, double x1, double y1) {
    return p.x() > x0 - 0.3 && p.x() < x1 + 0.3 && p.y() > y0 - 0.3 && p.y() < y1 + 0.3;
  };
  return !in(2.0, 5.5, 3.0, 6.5) && !in(7.0, 1.0, 8.5, 1.6) && !in(6.0, 5.0, 6.4, 7.0) &&
         !in(4.0, 0.0, 4.0, 1.5);
}

std::vector<Pair> SimulatedPairs(std::size_t count, const PreprocessOptions& pre) {
  const auto world = testing::RoomWorld();
  testing::ScanSpec spec;  // Intel-like: 180 beams, 1 deg, front half-plane, 1 cm noise
  spec.beams = 180;
  spec.angle_min = -90.0 * kDeg;
  spec.angle_increment = 1.0 * kDeg;
  spec.noise_std = 0.01;
  spec.outlier_rate = 0.02;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> ux(0.5, 9.5), uy(0.5, 7.5),
      uh(-std::numbers::pi, std::numbers::pi);
  std::uniform_real_distribution<double> step(-0.3, 0.3), turn(-15 * kDeg, 15 * kDeg);
  std::uniform_real_distribution<double> dt(-0.3, 0.3), dth(-10 * kDeg, 10 * kDeg);
  std::vector<Pair> pairs;
  while (pairs.size() < count) {
    const Pose2 a(ux(rng), uy(rng), uh(rng));
    const Pose2 b = a * Pose2(step(rng), step(rng), turn(rng));
    if (!Free(a.translation()) || !Free(b.translation()) || b.x() < 0.5 || b.x() > 9.5 ||
        b.y() < 0.5 || b.y() > 7.5)
      continue;
    Pair p;
    p.target = Preprocess(testing::RayCastScan(world, a, spec, &rng), pre);
    p.source = Preprocess(testing::RayCastScan(world, b, spec, &rng), pre);
    p.truth = a.between(b);
    p.guess = p.truth * Pose2(dt(rng), dt(rng), dth(rng));
    pairs.push_back(std::move(p));
  }
  return pairs;
}

void Print(const char* set, const Method& m, bool simulated) {
  std::printf(
      "%-6s %-18s median_us=%7.1f p99_us=%8.1f cpu_median_us=%7.1f cpu_p99_us=%7.1f converged=%.3f",
      set, m.name.c_str(), m.time.Quantile(0.5), m.time.Quantile(0.99), m.time.CpuQuantile(0.5),
      m.time.CpuQuantile(0.99), static_cast<double>(m.converged) / m.runs);
  if (simulated) {
    std::vector<double> e = m.error_mm;
    std::sort(e.begin(), e.end());
    std::printf(" success=%.3f median_err_mm=%.2f\n", static_cast<double>(m.success) / m.runs,
                e.empty() ? 0.0 : e[e.size() / 2]);
  } else {
    std::vector<double> c = m.consistency_cm;
    std::sort(c.begin(), c.end());
    std::printf(" fwd_bwd_consistent=%.3f median_loop_err_cm=%.3f\n",
                static_cast<double>(m.consistent) / m.runs * 2.0,
                c.empty() ? 0.0 : c[c.size() / 2]);
  }
}

/// The 2-D voxel filter against PCL's VoxelGrid behind the same interface, on `count` scans.
void BenchPreprocess(const std::string& path, std::size_t count, const PreprocessOptions& pre) {
  if (!std::filesystem::exists(path)) return;
  CarmenReader reader(path);
  Stats grid2d, pcl_grid;
  PreprocessOptions gated = pre;  // range gating only; then pcl::VoxelGrid
  gated.voxel_size = 0.0;
  gated.isolated_min_neighbors = 0;
  for (std::size_t n = 0; n < count;) {
    auto record = reader.Next();
    if (!record) break;
    if (auto* scan = std::get_if<LaserScan>(&*record)) {
      Timed(grid2d, [&] { return Preprocess(*scan, pre); });
      Timed(pcl_grid, [&] {
        PointCloud2 points = PclVoxelGridDownsample(Preprocess(*scan, gated), pre.voxel_size);
        if (pre.isolated_min_neighbors > 0) {
          points = RemoveIsolatedPoints(points, pre.isolated_radius, pre.isolated_min_neighbors);
        }
        return points;
      });
      ++n;
    }
  }
  std::printf(
      "preprocess grid2d_median_us=%.2f (cpu %.2f) pcl_voxelgrid_median_us=%.2f (cpu %.2f)\n",
      grid2d.Quantile(0.5), grid2d.CpuQuantile(0.5), pcl_grid.Quantile(0.5),
      pcl_grid.CpuQuantile(0.5));
}

/// The four methods compared: slam2d's ICP, with the point-to-line polish, PCL's stock and PCL's
/// on a nanoflann search.
struct Methods {
  Method ours{"slam2d_icp", {}, 0, 0, 0, 0, {}, {}};
  Method p2l{"slam2d_icp+p2l", {}, 0, 0, 0, 0, {}, {}};
  Method pcl{"pcl_icp_stock", {}, 0, 0, 0, 0, {}, {}};
  Method pcl_nano{"pcl_icp_nanoflann", {}, 0, 0, 0, 0, {}, {}};
};

/// The ICP settings and matchers compared.
struct Matchers {
  IcpOptions ours;      // defaults: gate 0.5 m shrinking to 0.1 m, 30 iterations
  IcpOptions ours_p2l;  // the pipeline's tracking setting: then the point-to-line polish
  PclIcp& pcl_stock;
  PclIcp& pcl_no_omp;
};

/// Consecutive Intel scan pairs, forward and backward from odometry: their consistency.
Methods BenchIntel(const std::string& path, std::size_t count, const PreprocessOptions& pre,
                   Matchers& m) {
  Methods r;
  if (!std::filesystem::exists(path)) {
    std::printf("intel: %s not found, skipped\n", path.c_str());
    return r;
  }
  std::size_t points = 0;
  const auto pairs = IntelPairs(path, count, pre);
  for (const Pair& p : pairs) {
    points += p.source.size();
    double err = 0.0;
    for (auto [method, o] : {std::pair{&r.ours, &m.ours}, std::pair{&r.p2l, &m.ours_p2l}}) {
      const IcpResult f =
          Timed(method->time, [&] { return Align(p.source, KdTree2(p.target), p.guess, *o); });
      const IcpResult b = Timed(method->time, [&] {
        return Align(p.target, KdTree2(p.source), p.guess.inverse(), *o);
      });
      method->converged += f.converged + b.converged;
      method->runs += 2;
      method->consistent += Consistent(f.T_target_source, b.T_target_source, &err);
      method->consistency_cm.push_back(err);
    }
    for (auto* method : {&r.pcl, &r.pcl_nano}) {
      PclIcp& icp = method == &r.pcl ? m.pcl_stock : m.pcl_no_omp;
      const auto pf = Timed(method->time, [&] { return icp.Align(p.source, p.target, p.guess); });
      const auto pb =
          Timed(method->time, [&] { return icp.Align(p.target, p.source, p.guess.inverse()); });
      method->converged += pf.converged + pb.converged;
      method->runs += 2;
      method->consistent += Consistent(pf.T_target_source, pb.T_target_source, &err);
      method->consistency_cm.push_back(err);
    }
  }
  std::printf(
      "intel: %zu consecutive pairs, %.1f points per scan after preprocessing\n", pairs.size(),
      pairs.empty() ? 0.0 : static_cast<double>(points) / static_cast<double>(pairs.size()));
  for (const Method* method : {&r.ours, &r.p2l, &r.pcl, &r.pcl_nano}) Print("intel", *method, false);
  return r;
}

/// Simulated room pairs with known truth: success and error.
Methods BenchSimulated(const std::vector<Pair>& sim, Matchers& m) {
  Methods r;
  const auto error_mm = [](const Pose2& estimate, const Pose2& truth) {
    return 1e3 * (estimate.translation() - truth.translation()).norm();
  };
  std::map<std::string, int> sim_status;
  int accurate_not_converged = 0;
  for (const Pair& p : sim) {
    const IcpResult o =
        Timed(r.ours.time, [&] { return Align(p.source, KdTree2(p.target), p.guess, m.ours); });
    sim_status[ToString(o.status)]++;
    accurate_not_converged += !o.converged && Success(o.T_target_source, p.truth);
    const IcpResult q = Timed(
        r.p2l.time, [&] { return Align(p.source, KdTree2(p.target), p.guess, m.ours_p2l); });
    for (auto [method, res] : {std::pair{&r.ours, &o}, std::pair{&r.p2l, &q}}) {
      method->runs++;
      method->converged += res->converged;
      method->success += res->converged && Success(res->T_target_source, p.truth);
      if (res->converged) method->error_mm.push_back(error_mm(res->T_target_source, p.truth));
    }
    for (auto* method : {&r.pcl, &r.pcl_nano}) {
      PclIcp& icp = method == &r.pcl ? m.pcl_stock : m.pcl_no_omp;
      const auto c = Timed(method->time, [&] { return icp.Align(p.source, p.target, p.guess); });
      method->runs++;
      method->converged += c.converged;
      method->success += c.converged && Success(c.T_target_source, p.truth);
      if (c.converged) method->error_mm.push_back(error_mm(c.T_target_source, p.truth));
    }
  }
  std::printf(
      "sim: %zu room pairs, 180 beams, noise 1 cm, 2%% outliers, guess error U(+-0.3 m, +-10 deg); "
      "success = converged and within 5 cm, 1 deg\n",
      sim.size());
  for (const Method* method : {&r.ours, &r.p2l, &r.pcl, &r.pcl_nano}) Print("sim", *method, true);
  std::printf("sim slam2d_icp status:");
  for (const auto& [name, n] : sim_status) std::printf(" %s=%d", name.c_str(), n);
  std::printf(" (accurate but not converged: %d)\n", accurate_not_converged);
  return r;
}

/// The correlative matcher on loop-closure-sized initial errors (up to 1.5 m, 25 deg), window
/// +-2 m, +-30 deg.
void BenchCorrelative(const std::vector<Pair>& sim) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dt(-1.5, 1.5), dth(-25 * kDeg, 25 * kDeg);
  Stats build, match;
  int ok = 0, runs = 0;
  for (std::size_t i = 0; i < std::min<std::size_t>(sim.size(), 200); ++i) {
    const Pair& p = sim[i];
    const LikelihoodGrid grid = Timed(build, [&] { return BuildLikelihoodGrid(p.target); });
    const Pose2 guess = p.truth * Pose2(dt(rng), dt(rng), dth(rng));
    const CorrelativeResult r = Timed(match, [&] { return MatchCorrelative(p.source, grid, guess); });
    ++runs;
    const Pose2 e = p.truth.between(r.T_target_source);
    ok += r.found && e.translation().norm() < 0.1 && std::abs(e.theta()) < 2.0 * kDeg;
  }
  std::printf(
      "correlative grid_build_median_us=%.1f (cpu %.1f) match_median_us=%.1f (cpu %.1f) "
      "match_p99_us=%.1f "
      "success(10cm,2deg)=%.3f runs=%d\n",
      build.Quantile(0.5), build.CpuQuantile(0.5), match.Quantile(0.5), match.CpuQuantile(0.5),
      match.Quantile(0.99), static_cast<double>(ok) / runs, runs);
}

/// The summary lines: the speed-up against PCL (Intel pairs, or the simulated ones without Intel).
void PrintSpeedup(const Methods& intel, const Methods& sim) {
  const bool have_intel = !intel.ours.time.us.empty();
  const Stats& ours_t = have_intel ? intel.ours.time : sim.ours.time;
  const Stats& pcl_t = have_intel ? intel.pcl.time : sim.pcl.time;
  const Stats& pcl_nano_t = have_intel ? intel.pcl_nano.time : sim.pcl_nano.time;
  const double ours_median = ours_t.Quantile(0.5), pcl_median = pcl_t.Quantile(0.5);
  const double pcl_nano_median = pcl_nano_t.Quantile(0.5);
  std::printf(
      "pcl_threading_share=%.3f of the gap (stock %.1f us vs nanoflann-search %.1f us per match, "
      "wall); "
      "cpu-time speedup=%.1f\n",
      (pcl_median - pcl_nano_median) / (pcl_median - ours_median), pcl_median, pcl_nano_median,
      pcl_t.CpuQuantile(0.5) / ours_t.CpuQuantile(0.5));
  std::printf("icp_vs_pcl speedup=%.1f ours_success=%.3f pcl_success=%.3f\n",
              pcl_median / ours_median, static_cast<double>(sim.ours.success) / sim.ours.runs,
              static_cast<double>(sim.pcl.success) / sim.pcl.runs);
}

int Main(int argc, char** argv) {
  const std::string path = argc > 1 && *argv[1] != '\0'
                               ? argv[1]
                               : std::string(SLAM2D_DEFAULT_SHARED_DATA) + "/carmen/intel.clf.gz";
  const std::size_t count = argc > 2 ? static_cast<std::size_t>(std::atol(argv[2])) : 1000;
  const PreprocessOptions pre;  // 0.1-30 m, 5 cm hand-written voxel filter
  const IcpOptions ours;
  PclIcpSettings pcl_settings;  // same gate (fixed), cap and epsilons
  pcl_settings.max_correspondence_distance = ours.max_correspondence_distance;
  pcl_settings.max_iterations = ours.max_iterations;
  pcl_settings.translation_epsilon = ours.translation_epsilon;
  pcl_settings.rotation_epsilon = ours.rotation_epsilon;
  pcl_settings.relative_error_epsilon = ours.relative_error_epsilon;
  PclIcpSettings pcl_nano = pcl_settings;
  pcl_nano.nanoflann_search = true;
  PclIcp pcl_stock(pcl_settings), pcl_no_omp(pcl_nano);
  IcpOptions ours_p2l = ours;
  ours_p2l.point_to_line_iterations = 10;
  Matchers matchers{ours, ours_p2l, pcl_stock, pcl_no_omp};

  std::printf(
      "# slam2d_bench_icp: %zu pairs per set, single thread, times per match incl. target tree\n",
      count);
  BenchPreprocess(path, count, pre);
  const Methods intel = BenchIntel(path, count, pre, matchers);
  const auto sim_pairs = SimulatedPairs(count, pre);
  const Methods sim = BenchSimulated(sim_pairs, matchers);
  BenchCorrelative(sim_pairs);
  PrintSpeedup(intel, sim);
  return 0;
}

}  // namespace
}  // namespace slam2d::bench

int main(int argc, char** argv) {
  return slam2d::bench::RunBenchMain("slam2d_bench_icp", slam2d::bench::Main, argc, argv);
}
