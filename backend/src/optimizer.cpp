// SPDX-License-Identifier: MIT
#include "slam2d/backend/optimizer.h"

#include <chrono>

#include "optimizer_core.h"
#include "slam2d/backend/graph_check.h"

namespace slam2d {

const char* ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kRelativeDecrease:
      return "relative decrease below tolerance";
    case StopReason::kSmallStep:
      return "step below tolerance";
    case StopReason::kMaxIterations:
      return "iteration limit";
    case StopReason::kNoProgress:
      return "no further decrease (lambda limit)";
    case StopReason::kNothingToDo:
      return "nothing to optimise";
  }
  return "unknown";
}

OptimizationSummary Optimize(PoseGraph& graph, const OptimizerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  ValidateGraph(graph);
  detail::OptimizerCore core(graph, options);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  OptimizationSummary summary = core.Run(graph, options);
  summary.setup_s = setup_s;
  summary.total_s += setup_s;
  return summary;
}

}  // namespace slam2d
