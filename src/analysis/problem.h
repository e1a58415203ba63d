// What every analysis shares: turning a model name or config file, a grid and parameter
// overrides into a model and grid (validated before anything is allocated or written), and
// rebuilding the problem of an existing run directory from its result.json (SPEC §5).
//
//   # run.toml — a config file; every key is optional except model
//   model = "acc"
//   grid = "acc-coarse"            # a name, a path, or an inline [grid] table
//   out = "runs/acc"
//   [params]                       # model parameters, as --set
//   gamma = 0.99
//   [solver]                       # SolverOptions (solve/solver.h); absent keys keep its defaults
//   method = "gauss-seidel"        # or "jacobi"
//   tol = 1e-9
//   max_sweeps = 1000000
//   semantics = "expected"         # or "sure"
//   kernel = "auto"                # or "columns", "scalar" (solve/solver.h SweepKernel)
//   precision = "float64"          # or "float32" (column kernel; solve/solver.h Precision)
//   [integrator]                   # IntegratorOptions (dynamics/integrator.h)
//   rtol = 1e-10
//   atol = 1e-12
//   between_samples = true         # a step meeting a constraint in (0, dt] is a violation
//   between_substeps = 8           # internal steps of at most dt / 8 while checking
//   hold = 4                       # held actions: a step is 4 of the model's dt (--hold)
//
// Command-line values override the config's, which override the options structs' defaults;
// solver and integrator values, whichever their source, are checked by SolverOptions::IsValid
// and IntegratorOptions::IsValid (a zero tolerance is refused, not read as "default").
//
// A .toml argument with [[state]] tables is a model file instead (models/file_model.h,
// models/examples/README.md), solved like a built-in model; a config's model may name one:
// model = "models/examples/acc.toml" (as given, else relative to the config's directory).
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/progress.h"
#include "dynamics/successors.h"
#include "grid/grid.h"
#include "model/model.h"
#include "regions/regions.h"
#include "solve/solver.h"

namespace frdp::analysis {

/// What the command line gave; an absent value is taken from the config file, else from
/// the options structs' defaults.
struct ProblemArgs {
  std::string model_or_config;
  std::optional<std::string> grid;  // name or grid .toml; else config's, else model's default
  std::vector<std::string> sets;    // "name=value"
  std::optional<std::string> out;   // else config's, else runs/<model>-<grid>
  // A task layout file (safety/layout.h): its parameters are set before the sets.
  std::optional<std::string> layout;
  std::optional<std::string> method, semantics, kernel, precision;  // SolverOptions' names
  std::optional<double> tol;
  std::optional<std::int64_t> max_sweeps;
  std::optional<std::int64_t> blocks;  // SolverOptions::blocks
  std::optional<double> rtol, atol;
  std::optional<std::string> max_memory;     // bytes with optional k/M/G suffix; else MemAvailable
  std::optional<std::string> table;          // TableStorage's names
  std::optional<std::string> interpolation;  // Interpolation's names; else the grid's
  std::optional<int> threads;                // OpenMP threads (>= 1); else all cores
  std::optional<bool> between_samples;       // else config's, else the model file's default
  std::optional<int> between_substeps;       // else config's, else the file's, else 8
  std::optional<std::string> goal_nodes;     // "terminal" or "continue"; else config's [solver]
  // Held actions: each step holds its action over `hold` steps of the model's dt (dt and
  // gamma become hold·dt and gamma^hold; goal, constraints and box are checked at each of the
  // hold samples: IntegratorOptions::samples). Else config's [integrator] hold, else 1.
  std::optional<int> hold;
  bool quiet = false;
  /// False: ResolveProblem does not refuse a grid whose whole solve would not fit here (the
  /// distributed solve checks each rank's slab instead).
  bool whole_grid_memory = true;
};

struct Problem {
  std::unique_ptr<Model> model;
  Grid grid;
  std::string grid_source;  // name or path the grid came from
  std::string config_path;  // "" when no config file
  SolverOptions solver;
  SuccessorOptions successors;
  std::string out;
  bool notes = true;  // BuildTable prints its memory estimate line (false: the Python
                      // package's progress=False)
  const ContinuousModel* continuous() const;
  const TabularModel* tabular() const;
};

/// A --max-memory budget: whole bytes, or with a k/M/G (10^3, 10^6, 10^9) suffix, in
/// [1, 2^50]; throws UserError naming the flag otherwise.
std::uint64_t ParseBytes(const std::string& s);

/// Resolves and validates everything; throws UserError on bad input. Nothing is written.
Problem ResolveProblem(const ProblemArgs& args);

/// The model file shipped in models/safety/ that answers to `name` ("point-goal" is
/// models/safety/point_goal.toml), or `name` itself when it is a .toml path, a built-in
/// model or no shipped file.
std::string ShippedModelFile(const std::string& name);

/// The problem of a model made elsewhere (a TabularModel from arrays, a model with its
/// parameters already set): its own grid if tabular, else `args.grid` or the model's default;
/// the options of `args` as in ResolveProblem (`args.sets` must be empty).
Problem ProblemForModel(std::unique_ptr<Model> model, const ProblemArgs& args);

/// Reconstructs the problem of an existing run directory from its result.json (model with
/// its recorded parameters, grid axes, solver and integrator options); `*result` receives
/// the parsed result.json. Throws UserError naming the directory if it is not a run.
Problem LoadRunProblem(const std::string& run_dir, nlohmann::json* result);

/// Why the successor table keeps less translation invariance than the model offers: names
/// each drift-free axis on which the grid is non-uniform (treated as a sub-node axis, its
/// stencils stored per node along it). "" when there is none.
std::string InvarianceNote(const ContinuousModel& model, const Grid& grid);

/// The sets of F (SPEC §1) on the problem's grid: volumes by the cell volume on uniform
/// grids, by node volumes on non-uniform ones, cell counts for tabular models.
RegionReport ProblemRegions(const Problem& p, const std::vector<double>& F, double zero_tol);

/// Builds the successor table (printing the memory estimate first when `progress` is on
/// and p.notes), refused first if the table and the solve, with `held_bytes` of arrays the
/// caller holds beside them (a warm start: WarmStartBytes), do not fit.
SuccessorTable BuildTable(const Problem& p, Progress& progress, double held_bytes = 0);

/// The largest --threads accepted: 4 per core, at least 64 (more only oversubscribe, and
/// OpenMP runtimes fail on very large teams).
int MaxThreads();
/// Sets the OpenMP thread count; throws UserError unless 1 <= `threads` <= MaxThreads().
void SetThreads(std::optional<int> threads);

}  // namespace frdp::analysis
