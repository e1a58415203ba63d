// The options every problem-solving subcommand shares (model or config, --grid, --set,
// solver and integrator options); their defaults, shown in --help, are the options structs'.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "analysis/problem.h"

namespace frdp::cli {

/// Registers the shared options on a subcommand; absent ones stay unset in `*args`.
void AddProblemOptions(CLI::App* cmd, analysis::ProblemArgs* args);

/// The help of every --threads option: its range [1, analysis::MaxThreads()].
std::string ThreadsHelp();

}  // namespace frdp::cli
