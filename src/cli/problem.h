// What every command shares: turning a model name or config file, --grid and --set into a
// model and grid (validated before anything is allocated or written), and writing the
// run directory's result.json and arrays (SPEC §5).
//
//   # run.toml — a config file; every key is optional except model
//   model = "acc"
//   grid = "acc-coarse"            # a name, a path, or an inline [grid] table
//   out = "runs/acc"
//   [params]                       # model parameters, as --set
//   gamma = 0.99
//   [solver]
//   method = "gauss-seidel"        # or "jacobi"
//   tol = 1e-9
//   max_sweeps = 1000000
//   semantics = "expected"         # or "sure"
//   kernel = "auto"                # or "columns", "scalar" (solve/solver.h SweepKernel)
//   [integrator]
//   rtol = 1e-10
//   atol = 1e-12
//
// A .toml argument with [[state]] tables is a model file instead (models/file_model.h,
// models/examples/README.md), solved like a built-in model; a config's model may name one:
// model = "models/examples/acc.toml" (as given, else relative to the config's directory).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "dynamics/successors.h"
#include "grid/grid.h"
#include "io/run_dir.h"
#include "model/model.h"
#include "regions/regions.h"
#include "solve/solver.h"

namespace frdp::cli {

/// What the command line gave; config-file values fill what it left unset.
struct ProblemArgs {
  std::string model_or_config;
  std::string grid;                 // "" = config's or model's default
  std::vector<std::string> sets;    // "name=value"
  std::string out;
  std::string method, semantics;    // "" = config's or default
  std::string kernel;               // "" = config's or auto; scalar | columns
  double tol = 0;                   // 0 = config's or default
  long long max_sweeps = 0;
  double rtol = 0, atol = 0;
  std::string max_memory;           // "" = MemAvailable; else bytes with optional k/M/G suffix
  std::string table;                // "" = auto; explicit | invariant
  int threads = 0;
  bool quiet = false;
};

struct Problem {
  std::unique_ptr<Model> model;
  Grid grid;
  std::string grid_source;          // name or path the grid came from
  std::string config_path;          // "" when no config file
  SolverOptions solver;
  SuccessorOptions successors;
  std::string out;
  const ContinuousModel* continuous() const;
  const TabularModel* tabular() const;
};

/// Resolves and validates everything; throws UserError on bad input. Nothing is written.
Problem ResolveProblem(const ProblemArgs& args);
/// Registers the shared options on a subcommand.
void AddProblemOptions(CLI::App* cmd, ProblemArgs* args);

/// Reconstructs the problem of an existing run directory from its result.json (model with
/// its recorded parameters, grid axes, solver and integrator options); `*result` receives
/// the parsed result.json. Throws UserError naming the directory if it is not a run.
Problem LoadRunProblem(const std::string& run_dir, nlohmann::json* result);

/// Builds the successor table (printing the memory estimate first).
SuccessorTable BuildTable(const Problem& p, Progress& progress);

/// The parts of result.json every run has: model, params, grid axes, actions, γ, dt,
/// successor statistics.
nlohmann::json DescribeRun(const Problem& p, const SuccessorTable& t);
/// The solver summary as JSON.
nlohmann::json DescribeSolve(const SolverOptions& o, const SolveSummary& s);
/// Array shape of node arrays: the grid's node counts in axis order.
std::vector<std::int64_t> NodeShape(const Grid& g);
/// Writes `j` as result.json into the run directory.
void WriteResultJson(const RunDir& dir, const nlohmann::json& j);

}  // namespace frdp::cli
