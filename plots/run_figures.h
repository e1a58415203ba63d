// Figures of a run (SPEC §7): the F heatmap of a 2-D run or of a 2-D slice / max-projection
// of a higher-dimensional one, with the zero-level boundaries, the γ^N level curves, the
// constraint lines and the goal outline; convergence curves; the FrozenLake map figure.
//
//   SliceSpec s;                       // default: axes 0 and 1, others at the node nearest 0
//   Field2D f = SliceField(grid, F, s, &description);
//   std::string svg = FHeatmapSvg({model, grid, F, bound, levels, s, title});
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "grid/grid.h"
#include "model/model.h"
#include "plots/field.h"

namespace frdp::plots {

struct SliceSpec {
  int x_axis = 0;  // grid axis drawn horizontally
  int y_axis = 1;  // grid axis drawn vertically
  /// Values of the other axes ("theta" → 0.05), snapped to the nearest node; axes not named
  /// sit at the node nearest 0 (or the middle node when 0 is outside the box).
  std::vector<std::pair<std::string, double>> fixed;
  bool project_max = false;  // max over the hidden axes instead of a slice
};

/// Parses "--slice name=value" items and "--axes a,b" against the grid; throws UserError.
SliceSpec ParseSlice(const Grid& grid, const std::vector<std::string>& fixed,
                     const std::string& axes, bool project_max);

/// The 2-D field of node values on the slice (or projection) and, in *description, what was
/// fixed ("xdot = 0, zdot = 0, ..." or "max over xdot, zdot, ...").
Field2D SliceField(const Grid& grid, const std::vector<double>& values, const SliceSpec& slice,
                   std::string* description);

struct FHeatmapInput {
  const Model& model;
  const Grid& grid;
  const std::vector<double>& F;  // at least grid.size() values
  double bound;                  // certified error: zero tolerance of the region boundaries
  std::vector<double> levels;    // γ^N levels drawn as labelled curves
  SliceSpec slice;
  std::string title;
};

/// F heatmap, diverging colour bar centred on 0, {F > 0} and {F ≥ 0} boundaries, γ^N levels
/// (legend names N), constraint lines and the goal outline (continuous models: the model's h
/// and g evaluated on a fine raster of the slice), legend.
std::string FHeatmapSvg(const FHeatmapInput& in);

/// Per-sweep change on a log axis.
std::string ConvergenceSvg(const std::vector<double>& change, const std::string& title);

/// Map, F per cell and greedy action arrows, for tabular models that have a map.
std::string MapSvg(const TabularModel& model, const std::vector<double>& F,
                   const std::vector<std::int32_t>& policy, const std::string& title);

/// One region snapshot: node labels (or any field whose {v > 0.5} is the region) and a title.
struct RegionSnapshot {
  std::string title;
  std::vector<double> region;  // grid.size() values, 1 inside
};

/// Small multiples of region snapshots (the paper's Figs. 7–8, exact): one panel per
/// snapshot, its region filled, with the reference region (e.g. F* > bound) drawn dashed in
/// every panel. Rows are the snapshot lists given (e.g. FRPI iterations, FPI sweeps).
std::string SnapshotsSvg(const Grid& grid, const SliceSpec& slice,
                         const std::vector<std::vector<RegionSnapshot>>& rows,
                         const std::vector<double>& reference, const std::string& reference_label,
                         const std::string& title);

/// Region size against sweeps: one series per named curve (x: sweeps, y: node count).
struct SizeCurve {
  std::string label;
  std::vector<double> sweeps, count;
};
std::string RegionSizeSvg(const std::vector<SizeCurve>& curves, double reference_count,
                          const std::string& reference_label, const std::string& title,
                          const std::string& frpi_evaluation = "");

}  // namespace frdp::plots
