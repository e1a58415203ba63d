// The size limits of a grid, checked (UserError) where a grid is built (Grid::Grid) and a
// successor table is planned (PlanTableLayout). Code that keeps per-axis or per-stencil
// scratch on the stack sizes it with these. Constants only: the column kernels, compiled
// per instruction set, include this header too.
#pragma once

namespace frdp {

/// Most axes a grid may have.
inline constexpr int kMaxDim = 16;
/// Most nodes in one interpolation stencil: 2^10, a multilinear grid of 10 axes (a simplex
/// stencil has dim + 1 ≤ kMaxDim + 1 nodes).
inline constexpr int kMaxStencil = 1 << 10;

}  // namespace frdp
