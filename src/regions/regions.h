// The four sets of SPEC §1 and the N-step FR regions, counted on grid nodes.
//
// A grid value F carries a certified error bound b (‖F - F*‖∞ ≤ b), so a node is counted
//   FR            {F > 0}     when F >  b   (certainly positive),
//   infeasible    {F < 0}     when F < -b   (certainly negative),
//   unreachable   {F = 0}     when |F| ≤ b  (indistinguishable from 0 at the certified accuracy),
//   feasible      {F ≥ 0}     = FR ∪ unreachable,
//   N-step FR     {F ≥ γ^N}   when F ≥ γ^N.
// Volumes are counts times the cell volume (Π spacings) for continuous models on uniform
// grids, sums of node volumes on non-uniform ones, counts of cells for tabular ones.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <vector>

namespace frdp {

struct SetStats {
  std::int64_t count = 0;
  double volume = 0;
};

struct RegionReport {
  double zero_tol = 0;
  SetStats fr, feasible, infeasible, unreachable;
  std::vector<double> levels;
  std::vector<SetStats> level_sets;  // {F ≥ level} per entry of levels
  // Continuous models: the grid's cells (boxes between 2^n neighbouring nodes, volumes their
  // extents: grid/cells.h) with every corner FR (the FR region's interior at the grid's
  // resolution), some corner FR (the band straddling its boundary), no corner FR.
  bool has_cells = false;
  SetStats cells_fr, cells_straddling, cells_not_fr;
  nlohmann::json ToJson() const;
};

enum class RegionLabel : std::int8_t { kInfeasible = -1, kUnreachable = 0, kFr = 1 };

/// Label of one value at tolerance `zero_tol`.
inline RegionLabel Classify(double f, double zero_tol) {
  if (f > zero_tol) return RegionLabel::kFr;
  if (f < -zero_tol) return RegionLabel::kInfeasible;
  return RegionLabel::kUnreachable;
}

/// Counts over the first `num_nodes` entries of F.
RegionReport CountRegions(const std::vector<double>& F, std::int64_t num_nodes, double zero_tol,
                          double cell_volume, const std::vector<double>& levels);
/// The same counts, with volumes summed node by node (node i stands for node_volume(i): a
/// non-uniform grid's Grid::NodeVolume).
RegionReport CountRegions(const std::vector<double>& F, std::int64_t num_nodes, double zero_tol,
                          const std::function<double(std::int64_t)>& node_volume,
                          const std::vector<double>& levels);

}  // namespace frdp
