// Marching squares + ring assembly.  The only translation unit of frdp that includes CGAL.
#include "plots/contour.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace frdp::plots {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_2;
using CgalPolygon = CGAL::Polygon_2<Kernel>;
using CgalPolygonWithHoles = CGAL::Polygon_with_holes_2<Kernel>;

// A boundary vertex is identified by an integer key, never by comparing coordinates:
//   key = 3 * node + kind, kind 0: the node itself (used only on the domain edge),
//   kind 1: the crossing on the edge node -> node + (1, 0) ("horizontal"),
//   kind 2: the crossing on the edge node -> node + (0, 1) ("vertical").
using Key = std::int64_t;

class Marcher {
 public:
  Marcher(const Field2D& f, double level, bool strict) : f_(f), level_(level), strict_(strict) {
    f.Validate();
    inside_.resize(f.v.size());
    for (size_t i = 0; i < f.v.size(); ++i) inside_[i] = Inside(f.v[i]);
  }

  Key NodeKey(int ix, int iy) const { return 3 * Node(ix, iy); }
  Key HKey(int ix, int iy) const { return 3 * Node(ix, iy) + 1; }
  Key VKey(int ix, int iy) const { return 3 * Node(ix, iy) + 2; }
  Key KeyCount() const { return 3 * static_cast<Key>(f_.v.size()); }
  bool In(int ix, int iy) const { return inside_[Node(ix, iy)]; }

  Point2 At(Key k) const {
    const Key node = k / 3;
    const int ix = static_cast<int>(node / f_.ny), iy = static_cast<int>(node % f_.ny);
    switch (k % 3) {
      case 0:
        return {f_.x(ix), f_.y(iy)};
      case 1: {
        const double t = Crossing(f_.at(ix, iy), f_.at(ix + 1, iy));
        const double x0 = f_.x(ix), x1 = f_.x(ix + 1);
        return {x0 + t * (x1 - x0), f_.y(iy)};
      }
      default: {
        const double t = Crossing(f_.at(ix, iy), f_.at(ix, iy + 1));
        const double y0 = f_.y(iy), y1 = f_.y(iy + 1);
        return {f_.x(ix), y0 + t * (y1 - y0)};
      }
    }
  }

  // Emits the oriented segments (region on the left) of cell (i, j) through emit(from, to).
  template <class Emit>
  void Cell(int i, int j, Emit&& emit) const {
    const bool in[4] = {In(i, j), In(i + 1, j), In(i + 1, j + 1), In(i, j + 1)};
    // Edge k joins corner k and corner k+1 (counter-clockwise around the cell).
    const Key edge[4] = {HKey(i, j), VKey(i + 1, j), HKey(i, j + 1), VKey(i, j)};
    const int n_in = in[0] + in[1] + in[2] + in[3];
    if (n_in == 0 || n_in == 4) return;
    if (n_in == 2 && in[0] == in[2]) {  // saddle: in[0] == in[2] != in[1] == in[3]
      const double a[4] = {f_.at(i, j) - level_, f_.at(i + 1, j) - level_,
                           f_.at(i + 1, j + 1) - level_, f_.at(i, j + 1) - level_};
      const double s = (a[0] * a[2] - a[1] * a[3]) / (a[0] + a[2] - a[1] - a[3]);
      const bool connected = strict_ ? s > 0.0 : s >= 0.0;  // saddle inside: insides joined
      // Cut off the corners of the class that is *not* connected through the cell centre.
      for (int m = 0; m < 4; ++m) {
        if (in[m] == connected) continue;
        const Key before = edge[(m + 3) % 4], after = edge[m];
        if (in[m])
          emit(after, before);
        else
          emit(before, after);
      }
      return;
    }
    Key from = -1, to = -1;
    for (int k = 0; k < 4; ++k) {
      if (in[k] == in[(k + 1) % 4]) continue;
      (in[k] ? from : to) = edge[k];
    }
    emit(from, to);
  }

  // Emits the parts of the domain edge inside the region, counter-clockwise.
  template <class Emit>
  void Border(Emit&& emit) const {
    const int nx = f_.nx, ny = f_.ny;
    auto side = [&](int ax, int ay, int bx, int by, Key crossing) {
      const bool ia = In(ax, ay), ib = In(bx, by);
      if (ia && ib)
        emit(NodeKey(ax, ay), NodeKey(bx, by));
      else if (ia)
        emit(NodeKey(ax, ay), crossing);
      else if (ib)
        emit(crossing, NodeKey(bx, by));
    };
    for (int i = 0; i + 1 < nx; ++i) side(i, 0, i + 1, 0, HKey(i, 0));
    for (int j = 0; j + 1 < ny; ++j) side(nx - 1, j, nx - 1, j + 1, VKey(nx - 1, j));
    for (int i = nx - 2; i >= 0; --i) side(i + 1, ny - 1, i, ny - 1, HKey(i, ny - 1));
    for (int j = ny - 2; j >= 0; --j) side(0, j + 1, 0, j, VKey(0, j));
  }

 private:
  Key Node(int ix, int iy) const { return static_cast<Key>(ix) * f_.ny + iy; }
  bool Inside(double v) const { return strict_ ? v > level_ : v >= level_; }

  // Position of the crossing along the edge from value va to value vb (one inside, one not),
  // as a fraction from the first node, kept off both nodes by kEdgeEps.
  double Crossing(double va, double vb) const {
    double t = (level_ - va) / (vb - va);
    if (!std::isfinite(t)) t = 0.5;  // NaN or infinite endpoint: no meaningful interpolation
    return std::clamp(t, kEdgeEps, 1.0 - kEdgeEps);
  }

  const Field2D& f_;
  double level_;
  bool strict_;
  std::vector<char> inside_;
};

// A directed graph in which every key has at most one successor and one predecessor.
struct Chains {
  explicit Chains(Key n) : next(n, -1), has_prev(n, 0) {}
  void Add(Key from, Key to) {
    if (next[from] != -1 || has_prev[to]) throw std::logic_error("contour: non-manifold chain");
    next[from] = to;
    has_prev[to] = 1;
  }
  // Walks every chain once: open chains (from keys without predecessor) first, then cycles.
  template <class Visit>
  void Walk(Visit&& visit) {
    std::vector<char> used(next.size(), 0);
    std::vector<Key> chain;
    auto run = [&](Key start) {
      chain.clear();
      Key k = start;
      while (k != -1 && !used[k]) {
        used[k] = 1;
        chain.push_back(k);
        k = next[k];
      }
      visit(chain, k == start);
    };
    const Key n = static_cast<Key>(next.size());
    for (Key k = 0; k < n; ++k)
      if (next[k] != -1 && !has_prev[k] && !used[k]) run(k);
    for (Key k = 0; k < n; ++k)
      if (next[k] != -1 && !used[k]) run(k);
  }
  std::vector<Key> next;
  std::vector<char> has_prev;
};

double RingLength(const std::vector<Point2>& p) {
  double len = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Point2& a = p[i];
    const Point2& b = p[(i + 1) % p.size()];
    len += std::hypot(b.x - a.x, b.y - a.y);
  }
  return len;
}

CgalPolygon ToCgal(const std::vector<Point2>& pts) {
  CgalPolygon poly;
  for (const Point2& p : pts) poly.push_back(CgalPoint(p.x, p.y));
  return poly;
}

std::vector<Point2> FromCgal(const CgalPolygon& poly) {
  std::vector<Point2> pts;
  pts.reserve(poly.size());
  for (auto it = poly.vertices_begin(); it != poly.vertices_end(); ++it)
    pts.push_back({CGAL::to_double(it->x()), CGAL::to_double(it->y())});
  return pts;
}

}  // namespace

std::vector<Region> SuperlevelRegions(const Field2D& f, double level, bool strict) {
  const Marcher m(f, level, strict);
  Chains chains(m.KeyCount());
  auto add = [&](Key a, Key b) { chains.Add(a, b); };
  for (int i = 0; i + 1 < f.nx; ++i)
    for (int j = 0; j + 1 < f.ny; ++j) m.Cell(i, j, add);
  m.Border(add);

  // Closed rings as CGAL polygons; node vertices strictly inside a straight run of the domain
  // edge are dropped (their neighbours share the same x or the same y exactly).
  std::vector<CgalPolygon> rings;
  chains.Walk([&](const std::vector<Key>& keys, bool closed) {
    if (!closed) throw std::logic_error("contour: open superlevel boundary");
    std::vector<Point2> pts(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) pts[i] = m.At(keys[i]);
    std::vector<Point2> kept;
    const size_t n = pts.size();
    for (size_t i = 0; i < n; ++i) {
      const Point2 &a = pts[(i + n - 1) % n], &b = pts[i], &c = pts[(i + 1) % n];
      const bool straight = (a.x == b.x && b.x == c.x) || (a.y == b.y && b.y == c.y);
      if (!(keys[i] % 3 == 0 && straight)) kept.push_back(b);
    }
    rings.push_back(ToCgal(kept));
  });

  // Outer rings are counter-clockwise by construction, holes clockwise; the exact orientation
  // predicate decides.  A hole belongs to the smallest outer ring that contains it.
  std::vector<size_t> outers, holes;
  std::vector<double> abs_area(rings.size());
  for (size_t r = 0; r < rings.size(); ++r) {
    abs_area[r] = std::abs(CGAL::to_double(rings[r].area()));
    (rings[r].orientation() == CGAL::COUNTERCLOCKWISE ? outers : holes).push_back(r);
  }
  std::vector<CgalPolygonWithHoles> pwh;
  pwh.reserve(outers.size());
  for (size_t o : outers) pwh.emplace_back(rings[o]);
  for (size_t h : holes) {
    const CgalPolygon& hole = rings[h];
    const auto box = hole.bbox();
    long best = -1;
    for (size_t k = 0; k < outers.size(); ++k) {
      const CgalPolygon& outer = rings[outers[k]];
      if (!CGAL::do_overlap(box, outer.bbox())) continue;
      if (best >= 0 && abs_area[outers[k]] >= abs_area[outers[best]]) continue;
      // Rings never touch, so any hole vertex not on the outer ring decides containment.
      CGAL::Bounded_side side = CGAL::ON_BOUNDARY;
      for (auto v = hole.vertices_begin(); v != hole.vertices_end() && side == CGAL::ON_BOUNDARY;
           ++v)
        side = outer.bounded_side(*v);
      if (side == CGAL::ON_BOUNDED_SIDE) best = static_cast<long>(k);
    }
    if (best < 0) throw std::logic_error("contour: hole without an enclosing outer ring");
    pwh[best].add_hole(hole);
  }

  std::vector<Region> out;
  out.reserve(pwh.size());
  for (const CgalPolygonWithHoles& p : pwh) {
    Region r;
    r.outer.pts = FromCgal(p.outer_boundary());
    double area = CGAL::to_double(p.outer_boundary().area());
    r.perimeter = RingLength(r.outer.pts);
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
      r.holes.push_back({FromCgal(*h)});
      area += CGAL::to_double(h->area());  // negative: holes are clockwise
      r.perimeter += RingLength(r.holes.back().pts);
    }
    r.area = area;
    out.push_back(std::move(r));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Region& a, const Region& b) { return a.area > b.area; });
  return out;
}

std::vector<std::vector<Point2>> LevelCurves(const Field2D& f, double level) {
  const Marcher m(f, level, /*strict=*/false);
  Chains chains(m.KeyCount());
  auto add = [&](Key a, Key b) { chains.Add(a, b); };
  for (int i = 0; i + 1 < f.nx; ++i)
    for (int j = 0; j + 1 < f.ny; ++j) m.Cell(i, j, add);
  std::vector<std::vector<Point2>> curves;
  chains.Walk([&](const std::vector<Key>& keys, bool closed) {
    std::vector<Point2> pts;
    pts.reserve(keys.size() + 1);
    for (Key k : keys) pts.push_back(m.At(k));
    if (closed) pts.push_back(pts.front());
    curves.push_back(std::move(pts));
  });
  return curves;
}

}  // namespace frdp::plots
