// The options every problem-solving subcommand shares (model or config, --grid, --set,
// solver and integrator options); their defaults, shown in --help, are the options structs'.
#pragma once

#include <CLI/CLI.hpp>

#include "analysis/problem.h"

namespace frdp::cli {

/// Registers the shared options on a subcommand; absent ones stay unset in `*args`.
void AddProblemOptions(CLI::App* cmd, analysis::ProblemArgs* args);

}  // namespace frdp::cli
