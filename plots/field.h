// A 2-D scalar field sampled on a uniform node grid, plus a plain 2-D point.
// Plain C++ on purpose: no CGAL (or other heavy) types may leak into plots/ headers.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace frdp::plots {

struct Point2 {
  double x = 0.0, y = 0.0;
};

// Node (ix, iy) sits at (x(ix), y(iy)); the value is v[ix * ny + iy] (C order, x axis first).
// The nodes are evenly spaced over [x_lo, x_hi] unless `xs` lists them (a non-uniform grid
// axis: graded or explicit nodes), likewise for y.
struct Field2D {
  std::string x_name, x_unit, y_name, y_unit;             // e.g. "ds", "m"
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;  // coordinates of the first/last nodes
  int nx = 0, ny = 0;                                     // node counts (>= 2 each)
  std::vector<double> v;                                  // size nx * ny
  std::vector<double> xs, ys;  // the node coordinates of a non-uniform axis (empty: uniform)

  double x(int ix) const {
    if (!xs.empty()) return xs[ix];
    return ix == nx - 1 ? x_hi : x_lo + (x_hi - x_lo) * ix / (nx - 1);
  }
  double y(int iy) const {
    if (!ys.empty()) return ys[iy];
    return iy == ny - 1 ? y_hi : y_lo + (y_hi - y_lo) * iy / (ny - 1);
  }
  double at(int ix, int iy) const { return v[static_cast<size_t>(ix) * ny + iy]; }
  double hx() const { return (x_hi - x_lo) / (nx - 1); }  // the spacing of a uniform axis
  double hy() const { return (y_hi - y_lo) / (ny - 1); }
  bool uniform() const { return xs.empty() && ys.empty(); }
  // Where the index coordinate u ∈ [0, nx - 1] (between nodes: linearly between them) lies
  // as an index of evenly spaced nodes over [x_lo, x_hi]: u itself on a uniform axis. Figures
  // draw cells in evenly spaced index units; this puts a non-uniform axis' cell edges there.
  double EvenX(double u) const { return Even(xs, x_lo, x_hi, nx, u); }
  double EvenY(double u) const { return Even(ys, y_lo, y_hi, ny, u); }

  // Throws std::invalid_argument unless nx, ny >= 2, x_lo < x_hi, y_lo < y_hi, v.size() == nx*ny,
  // and xs, ys (if given) hold nx, ny increasing coordinates from x_lo to x_hi (y_lo to y_hi).
  void Validate() const {
    if (nx < 2 || ny < 2) throw std::invalid_argument("Field2D: nx and ny must be >= 2");
    if (!(x_lo < x_hi) || !(y_lo < y_hi)) throw std::invalid_argument("Field2D: empty extent");
    if (v.size() != static_cast<size_t>(nx) * static_cast<size_t>(ny))
      throw std::invalid_argument("Field2D: v.size() != nx * ny");
    auto check = [](const std::vector<double>& c, int n, double lo, double hi) {
      if (c.empty()) return;
      bool ok = c.size() == static_cast<size_t>(n) && c.front() == lo && c.back() == hi;
      for (size_t i = 1; ok && i < c.size(); ++i) ok = c[i - 1] < c[i];
      if (!ok) throw std::invalid_argument("Field2D: node coordinates not increasing over the extent");
    };
    check(xs, nx, x_lo, x_hi);
    check(ys, ny, y_lo, y_hi);
  }

 private:
  static double Even(const std::vector<double>& c, double lo, double hi, int n, double u) {
    if (c.empty()) return u;
    const int i = u <= 0 ? 0 : u >= n - 1 ? n - 2 : static_cast<int>(u);
    const double t = u - i, at = c[i] + t * (c[i + 1] - c[i]);
    return (at - lo) / (hi - lo) * (n - 1);
  }
};

// Samples f(x, y) on an nx-by-ny node grid over [x_lo, x_hi] x [y_lo, y_hi].
template <class F>
Field2D SampleField(double x_lo, double x_hi, int nx, double y_lo, double y_hi, int ny, F&& f) {
  Field2D g;
  g.x_lo = x_lo, g.x_hi = x_hi, g.y_lo = y_lo, g.y_hi = y_hi, g.nx = nx, g.ny = ny;
  g.v.resize(static_cast<size_t>(nx) * ny);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) g.v[static_cast<size_t>(i) * ny + j] = f(g.x(i), g.y(j));
  return g;
}

}  // namespace frdp::plots
