#include "distributed/slab.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "common/error.h"
#include "dynamics/integrator.h"
#include "grid/limits.h"

namespace frdp {

bool SlabsApply(const TableLayout& l) {
  return l.invariant() && l.sub_div == 1 && l.wrap_axes.empty() && !l.sub_node_axes.empty() &&
         l.columns.whole();
}

std::vector<std::int64_t> SlabPlan::LocalBounds() const {
  std::vector<std::int64_t> b;
  for (int k = block_lo; k <= block_hi; ++k) b.push_back(bounds[k] - range.lo);
  return b;
}

std::int64_t SlabPlan::HaloValues() const {
  return (range.own_lo - range.lo + range.hi - range.own_hi) * rows;
}

SlabPlan PlanSlabs(const TableLayout& whole, const Grid& grid, int ranks, int rank, int blocks,
                   int halo_planes) {
  FRDP_ASSERT(SlabsApply(whole));
  SlabPlan p;
  p.ranks = ranks;
  p.rank = rank;
  p.blocks = blocks;
  p.axis = whole.sub_node_axes.front();
  p.columns = whole.sub_size;
  p.rows = whole.num_nodes / whole.sub_size;
  p.plane = whole.sub_size / grid.axis(p.axis).n;
  p.halo_planes = halo_planes;
  FRDP_THROW_UNLESS(ranks >= 1 && rank >= 0 && rank < ranks, Str("bad rank ", rank, " of ", ranks));
  FRDP_THROW_UNLESS(
      blocks >= ranks && blocks <= p.columns,
      Str("grid '", grid.name(), "': ", ranks, " ranks need between ", ranks, " and ", p.columns,
          " Gauss-Seidel blocks (one per column at most), got ", blocks, "; set --blocks"));
  p.bounds.resize(blocks + 1);
  for (int b = 0; b <= blocks; ++b) p.bounds[b] = p.columns * b / blocks;
  p.block_lo = static_cast<int>(static_cast<std::int64_t>(blocks) * rank / ranks);
  p.block_hi = static_cast<int>(static_cast<std::int64_t>(blocks) * (rank + 1) / ranks);
  ColumnRange& c = p.range;
  c.own_lo = p.bounds[p.block_lo];
  c.own_hi = p.bounds[p.block_hi];
  const std::int64_t n = grid.axis(p.axis).n;
  if (grid.axis(p.axis).periodic) {  // stencils wrap around the axis: hold all of it
    c.lo = 0;
    c.hi = p.columns;
  } else {
    c.lo = std::max<std::int64_t>(0, c.own_lo / p.plane - halo_planes) * p.plane;
    c.hi = std::min<std::int64_t>(n, (c.own_hi + p.plane - 1) / p.plane + halo_planes) * p.plane;
  }
  return p;
}

std::vector<HaloCandidate> HaloByAxis(const TableLayout& whole, const Grid& grid,
                                      const std::vector<int>& reach) {
  const std::int64_t rows = whole.num_nodes / whole.sub_size;
  std::vector<HaloCandidate> out;
  for (int d : whole.sub_node_axes) {
    HaloCandidate c;
    c.axis = d;
    c.reach = reach[d];
    c.plane = whole.sub_size / grid.axis(d).n;
    c.inner_bytes = 2 * c.reach * c.plane * rows * 8;
    out.push_back(c);
  }
  return out;
}

std::vector<int> StencilReach(const ContinuousModel& model, const Grid& grid,
                              const TableLayout& whole, const IntegratorOptions& integrator,
                              std::int64_t own_lo, std::int64_t own_hi) {
  const int n = grid.dim();
  const int A = whole.num_actions;
  const std::vector<int>& sub_axes = whole.sub_node_axes;
  std::vector<int> reach(n, 0);
  const std::int64_t flows = (own_hi - own_lo) * A;
#pragma omp parallel
  {
    FlowIntegrator flow(model, integrator);
    std::vector<int> mine(n, 0);
    std::array<double, kMaxDim> x, x1;
#pragma omp for schedule(dynamic, 64)
    for (std::int64_t f = 0; f < flows; ++f) {
      std::int64_t s = own_lo + f / A;
      for (int d = 0; d < n; ++d) x[d] = grid.axis(d).node(0);
      for (int k = static_cast<int>(sub_axes.size()) - 1; k >= 0; --k) {
        const Axis& ax = grid.axis(sub_axes[k]);
        x[sub_axes[k]] = ax.node(static_cast<int>(s % ax.n));
        s /= ax.n;
      }
      flow.Step(x.data(), model.actions()[f % A].data(), model.dt(), x1.data());
      for (int d : sub_axes) {
        const Axis& ax = grid.axis(d);
        const double steps = std::ceil(std::abs(x1[d] - x[d]) / ax.spacing()) + 1;
        mine[d] = std::max(mine[d], static_cast<int>(std::min<double>(steps, ax.n)));
      }
    }
#pragma omp critical
    for (int d = 0; d < n; ++d) reach[d] = std::max(reach[d], mine[d]);
  }
  return reach;
}

}  // namespace frdp
