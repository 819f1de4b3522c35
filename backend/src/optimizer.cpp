// SPDX-License-Identifier: MIT
#include "slam2d/backend/optimizer.h"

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
  ValidateGraph(graph);
  detail::OptimizerCore core(graph, options);
  return core.Run(graph, options);
}

}  // namespace slam2d
