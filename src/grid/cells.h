// The grid's cells by their corners: a cell is the box between 2^n neighbouring nodes (on a
// periodic axis also the one between its last node and its first), and a set of nodes
// splits the cells into those with every corner in it, those with some, and those with
// none. For the FR nodes these are the FR region's interior at the grid's resolution, the
// band of cells straddling its boundary, and the cells the grid puts wholly outside
// (regions.h's `cells`; verify's claims_by_cell checks points of the first and the last,
// CellSideAt).
//
//   const CellCounts c = CountCellsByCorners(grid, [&](std::int64_t i) { return F[i] > b; });
//   c.all.volume, c.some.volume, c.none.volume        // they sum to the box's volume
//
// Memory: three slabs of size() / axis(0).n bytes (the cells are swept slab by slab along
// axis 0), not a byte per node.
#pragma once

#include <cstdint>
#include <functional>

#include "grid/grid.h"

namespace frdp {

struct CellCount {
  std::int64_t count = 0;
  double volume = 0;  // Σ over the cells of Π_d their extent along d
};

struct CellCounts {
  CellCount all, some, none;  // every corner in the set; some but not every; none
};

/// Counts the cells of `grid` by how many of their corners satisfy `in` (called once per
/// node, in index order).
CellCounts CountCellsByCorners(const Grid& grid, const std::function<bool(std::int64_t)>& in);

/// The same for the one cell holding x (inside the box, wrapped; a point on a node or on the
/// upper face counts in the cell Grid::AxisCell gives): +1 if every one of its 2^n corners
/// satisfies `in`, -1 if none does, 0 if some do. Whole cells, whatever the grid's
/// interpolation (a simplex stencil is n + 1 of the cell's corners).
int CellSideAt(const Grid& grid, const double* x, const std::function<bool(std::int64_t)>& in);

}  // namespace frdp
