// The figures a run directory carries in figures/ (SPEC §7), shared by `frdp solve` (by
// default) and `frdp plot`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/problem.h"
#include "grid/slice.h"
#include "plots/run_figures.h"

namespace frdp::analysis {

struct FigureData {
  const std::vector<double>* F = nullptr;             // ≥ num_nodes values
  const std::vector<std::int32_t>* policy = nullptr;  // may be null
  double bound = 0;
  std::vector<double> history;                // per-sweep change; may be empty
  std::string suffix;                         // "", "_sure" or "_expected"
  std::optional<std::vector<double>> levels;  // default: the model's γ^N levels
};

/// The slice a run's F figure shows: the `--slice` specs joined into one (grid/slice.h), the
/// free pair from `axes` ("a,b"; absent: the first two axes the specs leave unnamed).
Slice FigureSlice(const Grid& g, const std::vector<std::string>& specs,
                  const std::optional<std::string>& axes);

/// Writes F<suffix>.svg (heatmap or map) and convergence<suffix>.svg into `dir` (created);
/// returns the files written. Every file is written atomically.
std::vector<std::string> WriteFigures(const std::string& dir, const Problem& p,
                                      const FigureData& data, const Slice& slice, bool project_max);

}  // namespace frdp::analysis
