// SPDX-License-Identifier: MIT
// Each subcommand of `slam2d` lives in cmd_<name>.cpp and registers itself on the app.
#pragma once

#include <CLI/CLI.hpp>

namespace slam2d::tools {

void RegisterInfoCommand(CLI::App& app);
void RegisterOptimizeCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterEvalCommand(CLI::App& app);
void RegisterMapCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);

/// Exit code of a command that failed on bad input or a failed run.
inline constexpr int kExitFailure = 1;
/// Exit code for bad usage (CLI11's own errors).
inline constexpr int kExitUsage = 2;

}  // namespace slam2d::tools
