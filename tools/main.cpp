// SPDX-License-Identifier: MIT
// slam2d: graph-based 2-D lidar SLAM from the command line.
#include <exception>
#include <iostream>

#include "commands.h"
#include "slam2d/core/error.h"
#include "slam2d/core/process_memory.h"

int main(int argc, char** argv) {
  slam2d::RetainFreedMemory();
  CLI::App app{"slam2d: graph-based 2-D lidar SLAM (ICP front end, sparse SE(2) back end)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "slam2d 0.1.0");
  using namespace slam2d::tools;
  // Every option's default shows in --help; the global flags may follow the command's name.
  app.option_defaults()->always_capture_default();
  app.fallthrough();
  auto* quiet = app.add_flag("-q,--quiet", Output().quiet,
                             "Print only the result, warnings and errors (no progress or summary)");
  app.add_flag("-v,--verbose", Output().verbose,
               "Print more on stderr (run: every tracking match and loop-closure decision)")
      ->excludes(quiet);
  app.footer(
      "Global options, before or after the command: -q,--quiet (only the result, warnings and "
      "errors), -v,--verbose (more on stderr).");
#ifdef SLAM2D_HAVE_CMD_RUN
  RegisterRunCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_LOCALIZE
  RegisterLocalizeCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_MERGE
  RegisterMergeCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_OPTIMIZE
  RegisterOptimizeCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_MAP
  RegisterMapCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_EVAL
  RegisterEvalCommand(app);
#endif
#ifdef SLAM2D_HAVE_CMD_SIMULATE
  RegisterSimulateCommand(app);
#endif
  RegisterInfoCommand(app);
  RegisterConvertCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a command that already reported its failure
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  } catch (const slam2d::Error& e) {
    std::cerr << "slam2d: error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "slam2d: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return 0;
}
