// A warm start for `frdp solve --warm-start RUN`: the F of an earlier (coarser) run of the
// same model on the same state box, interpolated onto this problem's grid nodes with the
// earlier grid's own interpolation (SPEC §2). The solver starts its sweep from it
// (solve/solver.h SolveRiskyBellman's `start`); D* is a γ-contraction, so the fixed point and
// the certificate ‖F - F*‖∞ ≤ γ/(1-γ)·r are those of a cold start, only the sweep count
// changes.
//
//   const WarmStart w = LoadWarmStart(problem, "runs/quad-hover-coarse");  // checks first
//   SolveRiskyBellman(table, gamma, problem.solver, progress, w.OnNodes(problem.grid));
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/problem.h"

namespace frdp::analysis {

struct WarmStart {
  Grid grid;              // the earlier run's grid
  std::vector<double> F;  // its F, one per node of `grid`
  nlohmann::json record;  // result.json's "warm_start": run, grid, nodes, params_differ
  /// F interpolated onto every node of `fine` (same box as `grid`).
  std::vector<double> OnNodes(const Grid& fine) const;
};

/// Reads an earlier run for a warm start of problem `p`. Throws UserError, naming what differs, if
/// `run` is not a run directory, is of another model, of a tabular model, or of another state box
/// (axis names, bounds, periodicity). Parameters may differ (the start is then further from the
/// fixed point); the record lists them.
WarmStart LoadWarmStart(const Problem& p, const std::string& run);

/// Bytes a warm start holds beside the table and the solve: the earlier run's F and the
/// start interpolated onto the `fine` grid's nodes (float64 each).
double WarmStartBytes(const WarmStart& w, const Grid& fine);

}  // namespace frdp::analysis
