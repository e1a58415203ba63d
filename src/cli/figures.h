// The figures a run directory carries in figures/ (SPEC §7), shared by `frdp solve` (by
// default) and `frdp plot`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli/problem.h"
#include "plots/run_figures.h"

namespace frdp::cli {

struct FigureData {
  const std::vector<double>* F = nullptr;             // ≥ num_nodes values
  const std::vector<std::int32_t>* policy = nullptr;  // may be null
  double bound = 0;
  std::vector<double> history;                        // per-sweep change; may be empty
  std::string suffix;                                 // "" or "_sure"
  std::optional<std::vector<double>> levels;          // default: the model's γ^N levels
};

/// Writes F<suffix>.svg (heatmap or map) and convergence<suffix>.svg into `dir` (created);
/// returns the files written. Every file is written atomically.
std::vector<std::string> WriteFigures(const std::string& dir, const Problem& p,
                                      const FigureData& data, const plots::SliceSpec& slice);

}  // namespace frdp::cli
