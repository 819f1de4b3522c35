// SPDX-License-Identifier: MIT
// Writes a generated Manhattan-world pose graph (bench/backend/manhattan_world.h) as g2o.
//   slam2d_make_manhattan --poses N [--seed S] -o OUT.g2o [--truth TRUTH.g2o]
// OUT's vertices hold the odometry guess; TRUTH's the true poses (same edges).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "../common/bench_main.h"
#include "manhattan_world.h"
#include "slam2d/core/error.h"
#include "slam2d/core/graph_io.h"

namespace {

int Main(int argc, char** argv) {
  using namespace slam2d;
  bench::ManhattanOptions o;
  std::string out, truth;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (!std::strcmp(argv[i], "--poses") && more)
      o.poses = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seed") && more)
      o.seed = std::strtoul(argv[++i], nullptr, 10);
    else if (!std::strcmp(argv[i], "-o") && more)
      out = argv[++i];
    else if (!std::strcmp(argv[i], "--truth") && more)
      truth = argv[++i];
    else
      out.clear(), i = argc;
  }
  if (out.empty() || o.poses < 2) {
    std::fprintf(stderr, "usage: %s --poses N (>= 2) [--seed S] -o OUT.g2o [--truth T.g2o]\n",
                 argv[0]);
    return 2;
  }
  bench::ManhattanGraph m = bench::MakeManhattanWorld(o);
  WriteG2o(out, m.graph);
  if (!truth.empty()) {
    for (std::size_t i = 0; i < m.truth.size(); ++i) m.graph.nodes()[i].pose = m.truth[i];
    WriteG2o(truth, m.graph);
  }
  std::printf("%zu poses, %zu edges\n", m.graph.numNodes(), m.graph.numEdges());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return slam2d::bench::RunBenchMain("slam2d_make_manhattan", Main, argc, argv);
}
