#include "grid/cells.h"

#include <array>
#include <utility>
#include <vector>

namespace frdp {

namespace {

// Two bits per (partial) cell: 1 every corner so far is in the set, 2 some corner is.
inline std::uint8_t Combine(std::uint8_t a, std::uint8_t b) {
  return static_cast<std::uint8_t>((a & b & 1) | ((a | b) & 2));
}

// The extent of cell i along an axis: the spacing, or the gap to the next node.
inline double Extent(const Axis& a, int i) {
  return a.uniform() ? a.spacing() : a.nodes[i + 1] - a.nodes[i];
}

}  // namespace

CellCounts CountCellsByCorners(const Grid& g, const std::function<bool(std::int64_t)>& in) {
  const int n = g.dim();
  const Axis& a0 = g.axis(0);
  const std::int64_t slab = g.size() / a0.n;  // the nodes with one axis-0 index
  // A slab's nodes, reduced over axes 1..n-1: entry j holds the bits of the (n-1)-cell whose
  // lowest corner is node j (entries with no such cell are never read).
  auto load = [&](int i0, std::vector<std::uint8_t>& v) {
    const std::int64_t base = static_cast<std::int64_t>(i0) * slab;
    for (std::int64_t j = 0; j < slab; ++j) v[j] = in(base + j) ? 3 : 0;
    for (int d = 1; d < n; ++d) {
      const Axis& ax = g.axis(d);
      const std::int64_t s = g.stride(d), line = s * ax.n;
      for (std::int64_t o = 0; o < slab; o += line)
        for (std::int64_t r = 0; r < s; ++r) {
          std::uint8_t* p = v.data() + o + r;
          const std::uint8_t first = p[0];
          for (int i = 0; i + 1 < ax.n; ++i) p[i * s] = Combine(p[i * s], p[(i + 1) * s]);
          if (ax.periodic) p[(ax.n - 1) * s] = Combine(p[(ax.n - 1) * s], first);
        }
    }
  };
  const bool uniform = g.uniform();
  double uniform_volume = 1;  // every cell's volume on a uniform grid
  for (int d = 0; d < n; ++d) uniform_volume *= g.axis(d).spacing();
  CellCounts c;
  std::vector<std::uint8_t> cur(slab), next(slab), first;
  load(0, cur);
  if (a0.periodic) first = cur;
  const int cells0 = a0.periodic ? a0.n : a0.n - 1;
  std::array<int, kMaxDim> m{};
  for (int i0 = 0; i0 < cells0; ++i0) {
    if (i0 + 1 < a0.n)
      load(i0 + 1, next);
    else
      next = first;  // the periodic cell between the last slab and the first
    const double e0 = Extent(a0, i0);
    m.fill(0);
    for (std::int64_t j = 0; j < slab; ++j) {
      bool cell = true;  // node j is the lowest corner of a cell of axes 1..n-1
      double vol = e0;
      for (int d = 1; d < n && cell; ++d) {
        const Axis& ax = g.axis(d);
        cell = ax.periodic || m[d] + 1 < ax.n;
        if (cell && !uniform) vol *= Extent(ax, m[d]);
      }
      if (cell) {
        const std::uint8_t b = Combine(cur[j], next[j]);
        CellCount& k = b & 1 ? c.all : b & 2 ? c.some : c.none;
        ++k.count;
        if (!uniform) k.volume += vol;
      }
      for (int d = n - 1; d >= 1; --d) {  // the next node's multi-index (last axis fastest)
        if (++m[d] < g.axis(d).n) break;
        m[d] = 0;
      }
    }
    std::swap(cur, next);
  }
  if (uniform)
    for (CellCount* k : {&c.all, &c.some, &c.none})
      k->volume = static_cast<double>(k->count) * uniform_volume;
  return c;
}

int CellSideAt(const Grid& g, const double* x, const std::function<bool(std::int64_t)>& in) {
  const int n = g.dim();
  std::array<int, kMaxDim> i0, i1;
  for (int d = 0; d < n; ++d) {
    double f;
    g.AxisCell(d, x[d], &i0[d], &i1[d], &f);
  }
  bool some = false, not_all = false;
  for (std::int64_t c = 0; c < (std::int64_t{1} << n); ++c) {
    std::int64_t k = 0;
    for (int d = 0; d < n; ++d) k += g.stride(d) * ((c >> d) & 1 ? i1[d] : i0[d]);
    (in(k) ? some : not_all) = true;
    if (some && not_all) return 0;
  }
  return some ? 1 : -1;
}

}  // namespace frdp
