// `frdp solve` as a pipeline: F* by risky-Bellman iteration (eq. 9) on a resolved problem,
// its region labels and sets, written as a run directory (SPEC §5) with its figures.
//
//   ProblemArgs args;  args.model_or_config = "acc";  args.grid = "acc-coarse";
//   SolveReport r = RunSolve(args, SolveRunOptions{});   // writes runs/acc-acc-coarse
//   r.summary.termination;                               // converged or max_sweeps
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "analysis/run_record.h"
#include "io/run_dir.h"
#include "regions/regions.h"
#include "solve/solver.h"

namespace frdp::analysis {

struct SolveRunOptions {
  bool figures = true;             // figures/F.svg and figures/convergence.svg
  std::vector<std::string> slice;  // the figure's slice specs (analysis/figures.h FigureSlice)
  std::optional<std::string> warm_start;  // a run of the same model and box to start from
};

/// What the run found, for the caller to print; everything else is in the run directory.
struct SolveReport {
  std::string model, grid;
  std::string dir;       // the run directory written
  SolveSummary summary;  // of the requested semantics
  RegionReport regions;
  std::int64_t nodes = 0;
};

/// What a solve computed, before anything is written: the problem, the solution of the
/// requested semantics and, for tabular models, of the other one (SPEC §3), and result.json
/// without its "arrays", "figures" and "timings".
struct SolveOutcome {
  Problem problem;
  FrSolution solution;
  RegionReport regions;
  std::optional<FrSolution> other;  // tabular models: the other semantics
  RegionReport other_regions;
  std::string other_suffix;  // "_sure" or "_expected"
  nlohmann::json result;
  std::int64_t nodes = 0;
  double successors_s = 0;
};

/// The outcome of a solution computed elsewhere (the distributed solve, src/distributed/:
/// F on the whole grid, its table summed over the ranks): region labels, sets and result.json
/// of a continuous model's solve. `held_bytes`: arrays held beside the table and the solve
/// (a warm start's, WarmStartBytes), part of the memory estimate recorded.
SolveOutcome DescribeSolution(Problem problem, const TableSummary& table, FrSolution sol,
                              double held_bytes = 0);

/// Builds the successor table of a resolved problem and solves it (eq. 9), reporting to
/// `progress` (which may stop it by throwing Cancelled), from the F of the run `warm_start`
/// interpolated onto the grid if given (analysis/warm_start.h). Writes nothing.
SolveOutcome ComputeSolve(Problem problem, Progress& progress,
                          const std::optional<std::string>& warm_start = std::nullopt);

/// What a variant of the solve adds to its run directory before result.json is written:
/// arrays in `dir`, keys in `j`, figure paths (relative to the run) in `figures`, for the
/// solution `sol` of problem `p`.
using RunExtra = std::function<void(const Problem& p, const FrSolution& sol, const RunDir& dir,
                                    nlohmann::json& j, std::vector<std::string>& figures)>;

/// Writes a computed solve as the run directory `out` (atomically): F, policy and region
/// arrays of both semantics, convergence.csv, result.json, the figures and the contours of
/// the figure's slice (analysis/contours.h). `total_s` is recorded under timings; `extra`, if
/// set, adds to the run directory.
SolveReport WriteSolveRun(const SolveOutcome& outcome, const SolveRunOptions& options,
                          const std::string& out, double total_s, const RunExtra& extra = {});

/// Resolves the problem and refuses an unwritable output directory before anything is
/// computed; then builds the successor table, solves, and writes the run directory
/// atomically. Tabular models are solved under both semantics (SPEC §3): the other one is
/// written beside the requested one (F_sure.npy or F_expected.npy, ...). Throws UserError on
/// bad input, leaving nothing behind.
SolveReport RunSolve(const ProblemArgs& args, const SolveRunOptions& options);

/// RunSolve's work on a resolved problem whose output directory was validated: `start` is
/// when the run began (for total_s); `extra`, if set, adds to the run directory. `p` is moved
/// into the solve's outcome for the call and back after it (`extra` is given the problem).
SolveReport SolveAndWrite(Problem& p, const SolveRunOptions& options, Progress& progress,
                          std::chrono::steady_clock::time_point start, const RunExtra& extra);

}  // namespace frdp::analysis
