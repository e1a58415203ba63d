// How a distributed solve cuts the grid (no MPI here: every rank computes every rank's plan).
//
// The column sweep (solve/column_sweep.h) keeps the values as columns, one per sub-node s
// (the node's coordinates on the non-drift-free axes, in C order), and its Gauss–Seidel
// runs on B contiguous blocks of columns, block b = [S·b/B, S·(b+1)/B): in place within a
// block, the previous sweep's values of the other blocks. A rank owns the consecutive
// blocks [r·B/P, (r+1)·B/P): its columns are a slab along the outermost sub-node axis (the
// one of largest stride among the columns). A rank holds its own columns plus a halo of
// `halo_planes` hyperplanes of that axis on either side, the most any of its stencils
// reaches in one dt. Because the rank sweeps exactly its blocks, in the same order, with
// the other blocks' values from the previous sweep, the solve is the one-process solve
// with --blocks B, bitwise.
//
//   SlabPlan plan = PlanSlabs(layout, grid, /*ranks=*/4, /*rank=*/1, /*blocks=*/16, 2);
//   SuccessorOptions o;  o.columns = plan.range;   // BuildSuccessors builds the slab only
#pragma once

#include <cstdint>
#include <vector>

#include "dynamics/table_layout.h"
#include "grid/grid.h"
#include "model/model.h"

namespace frdp {

struct SlabPlan {
  int ranks = 1, rank = 0;
  int blocks = 1;                    // B, of the whole grid
  int axis = -1;                     // the slab axis (a grid axis), the outermost sub-node axis
  std::int64_t columns = 0;          // S, the grid's sub-nodes
  std::int64_t rows = 0;             // nodes per column (the drift-free axes' nodes)
  std::int64_t plane = 0;            // columns per hyperplane of the slab axis
  int halo_planes = 0;               // hyperplanes held beyond the own columns on each side
  std::vector<std::int64_t> bounds;  // B + 1 block bounds, grid column indices
  int block_lo = 0, block_hi = 0;    // this rank's blocks [block_lo, block_hi)
  ColumnRange range;                 // this rank's columns: held [lo, hi), owned [own_lo, own_hi)

  /// This rank's block bounds as local column indices (block_hi - block_lo + 1 entries).
  std::vector<std::int64_t> LocalBounds() const;
  /// Doubles of values this rank receives per halo exchange (its held columns owned by
  /// other ranks, times rows).
  std::int64_t HaloValues() const;
};

/// Whether a distributed solve applies to a table of this layout: invariant storage, the
/// drift-free axes leading, none periodic (the column sweep's default layout), at least one
/// sub-node axis.
bool SlabsApply(const TableLayout& whole);

/// The plan of `rank` of `ranks` for the whole-grid layout `whole` (SlabsApply) with
/// `blocks` blocks (ranks <= blocks <= columns) and a halo of `halo_planes` hyperplanes.
/// Throws UserError if the numbers do not fit.
SlabPlan PlanSlabs(const TableLayout& whole, const Grid& grid, int ranks, int rank, int blocks,
                   int halo_planes);

/// The halo a slab cut across one sub-node axis would receive per exchange: `reach`
/// hyperplanes (StencilReach along the axis) of `plane` columns of `rows` nodes on either
/// side of an inner slab, 2 · reach · plane · rows doubles. PlanSlabs cuts across the
/// outermost sub-node axis only (the blocks are ranges of the columns' C order, which the
/// one-process solve with the same blocks shares); these are the alternatives, measured.
struct HaloCandidate {
  int axis = -1;
  int reach = 0;
  std::int64_t plane = 0;
  std::int64_t inner_bytes = 0;
};
/// One per sub-node axis of `whole`, in axis order; `reach` as StencilReach gives it.
std::vector<HaloCandidate> HaloByAxis(const TableLayout& whole, const Grid& grid,
                                      const std::vector<int>& reach);

/// Per grid axis, the most nodes any stencil of the columns [own_lo, own_hi) (grid sub-node
/// indices) reaches along it in one dt: ceil(max |δ_d| / h_d) + 1 over the successors
/// x + δ = Φ(x, u) of those sub-nodes and all actions (0 on the drift-free axes). Integrates
/// one flow per (sub-node, action), like BuildSuccessors.
std::vector<int> StencilReach(const ContinuousModel& model, const Grid& grid,
                              const TableLayout& whole, const IntegratorOptions& integrator,
                              std::int64_t own_lo, std::int64_t own_hi);

}  // namespace frdp
