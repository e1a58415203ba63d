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
struct Field2D {
  std::string x_name, x_unit, y_name, y_unit;             // e.g. "ds", "m"
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;  // coordinates of the first/last nodes
  int nx = 0, ny = 0;                                     // node counts (>= 2 each)
  std::vector<double> v;                                  // size nx * ny

  double x(int ix) const { return ix == nx - 1 ? x_hi : x_lo + (x_hi - x_lo) * ix / (nx - 1); }
  double y(int iy) const { return iy == ny - 1 ? y_hi : y_lo + (y_hi - y_lo) * iy / (ny - 1); }
  double at(int ix, int iy) const { return v[static_cast<size_t>(ix) * ny + iy]; }
  double hx() const { return (x_hi - x_lo) / (nx - 1); }
  double hy() const { return (y_hi - y_lo) / (ny - 1); }

  // Throws std::invalid_argument unless nx, ny >= 2, x_lo < x_hi, y_lo < y_hi, v.size() == nx*ny.
  void Validate() const {
    if (nx < 2 || ny < 2) throw std::invalid_argument("Field2D: nx and ny must be >= 2");
    if (!(x_lo < x_hi) || !(y_lo < y_hi)) throw std::invalid_argument("Field2D: empty extent");
    if (v.size() != static_cast<size_t>(nx) * static_cast<size_t>(ny))
      throw std::invalid_argument("Field2D: v.size() != nx * ny");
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
