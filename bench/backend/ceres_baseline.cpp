// SPDX-License-Identifier: MIT
#include "ceres_baseline.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <vector>

namespace slam2d::bench {
namespace {

template <typename T>
T WrapAngle(const T& a) {
  const T two_pi(2.0 * M_PI);
  return a - two_pi * ceres::floor((a + T(M_PI)) / two_pi);
}

// g2o's EDGE_SE2 error, whitened with the upper Cholesky factor: r = L^T e, Omega = L L^T.
struct Se2Residual {
  Se2Residual(const Pose2& z, const Eigen::Matrix3d& information)
      : zx(z.x()), zy(z.y()), zt(z.theta()) {
    sqrt_info = Eigen::LLT<Eigen::Matrix3d>(information).matrixL().transpose();
  }
  template <typename T>
  bool operator()(const T* xi, const T* xj, T* r) const {
    using std::cos;
    using std::sin;
    const T ci = ceres::cos(xi[2]), si = ceres::sin(xi[2]);
    const T dx = xj[0] - xi[0], dy = xj[1] - xi[1];
    const T lx = ci * dx + si * dy - T(zx), ly = -si * dx + ci * dy - T(zy);
    const double cz = std::cos(zt), sz = std::sin(zt);
    T e[3] = {T(cz) * lx + T(sz) * ly, T(-sz) * lx + T(cz) * ly,
              WrapAngle(xj[2] - xi[2] - T(zt))};
    for (int a = 0; a < 3; ++a) {
      r[a] = T(0.0);
      for (int b = 0; b < 3; ++b) r[a] += T(sqrt_info(a, b)) * e[b];
    }
    return true;
  }
  double zx, zy, zt;
  Eigen::Matrix3d sqrt_info;
};

}  // namespace

CeresResult SolveWithCeres(PoseGraph& graph) {
  std::vector<double> x(3 * graph.numNodes());
  for (std::size_t i = 0; i < graph.numNodes(); ++i) {
    const Pose2& p = graph.nodes()[i].pose;
    x[3 * i] = p.x();
    x[3 * i + 1] = p.y();
    x[3 * i + 2] = p.theta();
  }
  ceres::Problem problem;
  for (const Edge& e : graph.edges()) {
    auto* cost = new ceres::AutoDiffCostFunction<Se2Residual, 3, 3, 3>(
        new Se2Residual(e.measurement, e.information));
    problem.AddResidualBlock(cost, nullptr, &x[3 * graph.IndexOf(e.from)],
                             &x[3 * graph.IndexOf(e.to)]);
  }
  if (graph.fixed().empty()) {
    problem.SetParameterBlockConstant(&x[0]);
  } else {
    for (NodeId id : graph.fixed()) problem.SetParameterBlockConstant(&x[3 * graph.IndexOf(id)]);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  options.num_threads = 1;
  options.max_num_iterations = 500;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(options, &problem, &summary);
  CeresResult out;
  out.solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.chi2 = 2.0 * summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  for (std::size_t i = 0; i < graph.numNodes(); ++i) {
    graph.nodes()[i].pose = Pose2(x[3 * i], x[3 * i + 1], x[3 * i + 2]);
  }
  return out;
}

}  // namespace slam2d::bench
