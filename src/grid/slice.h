// A 2-D slice of a grid: two free axes, every other axis fixed at a node. `frdp plot`,
// `frdp solve`'s figure and `frdp check`'s Hausdorff distance all read slices this way.
//
//   Grid g({{"x", "m", -1, 1, 21}, {"z", "m", -1, 1, 11}, {"th", "rad", -1, 1, 5}});
//   Slice s = ParseSlice(g, "x=0.04");  // z, th free; x at its node nearest 0.04 (x = 0)
//   Slice d = ParseSlice(g, "");        // x, z free; th at the node nearest 0 (th = 0)
//   d.Describe(g);                      // "x x z at th=0"
//
// Spec syntax: "axis=value[,axis=value...]". A named axis sits at the node nearest to
// value (periodic axes: value wrapped into [lo, hi) first; other axes: value must lie in
// [lo, hi]). Unnamed axes are free up to two (the first two unnamed, in axis order, unless
// the caller fixes the free pair); every other unnamed axis sits at DefaultSliceNode.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "grid/grid.h"

namespace frdp {

struct Slice {
  int ax = 0, ay = 1;      // free axes, ax drawn horizontally
  std::vector<int> fixed;  // node index per axis, grid.dim() entries (those of ax, ay unused)
  /// "ds x dv" for a 2-D grid, "x x z at xdot=0, zdot=0.25" otherwise.
  std::string Describe(const Grid& g) const;
};

/// The node a hidden axis sits at when no spec names it: the node nearest 0, clamped into
/// the box (node 0 when 0 < lo, node n-1 when 0 > hi).
int DefaultSliceNode(const Axis& a);

/// The slice of one spec (syntax above; "" fixes nothing). With `ax`, `ay` >= 0 the free
/// pair is given (distinct axes; the spec may not name them), else it is the first two
/// axes the spec leaves unnamed. Throws UserError naming the spec and the axis on an
/// unknown axis, a value that is not a number or lies outside the box, a fixed free axis,
/// fewer than two axes left free, or a grid of fewer than two axes.
Slice ParseSlice(const Grid& g, const std::string& spec, int ax = -1, int ay = -1);

/// The free pair of "a,b" (two distinct axis names, a drawn horizontally); throws
/// UserError naming an unknown axis.
std::pair<int, int> ParseSliceAxes(const Grid& g, const std::string& axes);

/// One slice per spec, free pair chosen per spec; no spec: the default slice (first two
/// axes free).
std::vector<Slice> ParseSlices(const Grid& g, const std::vector<std::string>& specs);

}  // namespace frdp
