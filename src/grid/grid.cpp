#include "grid/grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "common/error.h"

namespace frdp {

Grid::Grid(std::vector<Axis> axes, Interpolation interp, std::string name)
    : name_(std::move(name)), axes_(std::move(axes)), interp_(interp) {
  FRDP_THROW_UNLESS(!axes_.empty(), "a grid needs at least one axis");
  FRDP_THROW_UNLESS(dim() <= kMaxDim,
                    Str("a grid has at most ", kMaxDim, " axes, got ", axes_.size()));
  FRDP_THROW_UNLESS(
      stencil_size() <= kMaxStencil,
      Str("a multilinear grid of ", axes_.size(), " axes has stencils of 2^", axes_.size(),
          " nodes, more than ", kMaxStencil, "; use simplex interpolation"));
  strides_.assign(axes_.size(), 1);
  long double total = 1;
  for (const Axis& a : axes_) {
    FRDP_THROW_UNLESS(a.n >= 2, Str("axis '", a.name, "' needs n >= 2 nodes, got ", a.n));
    FRDP_THROW_UNLESS(std::isfinite(a.lo) && std::isfinite(a.hi) && a.lo < a.hi,
                      Str("axis '", a.name, "' needs finite lo < hi, got [", a.lo, ", ", a.hi,
                          "]"));
    total *= a.n;
  }
  FRDP_THROW_UNLESS(total < 9.0e15L, Str("grid has ", static_cast<double>(total),
                                         " nodes, more than frdp can index"));
  for (int d = dim() - 2; d >= 0; --d) strides_[d] = strides_[d + 1] * axes_[d + 1].n;
  size_ = strides_[0] * axes_[0].n;
}

int Grid::stencil_size() const {
  return interp_ == Interpolation::kSimplex ? dim() + 1 : (1 << dim());
}

double Grid::cell_volume() const {
  double v = 1;
  for (const Axis& a : axes_) v *= a.spacing();
  return v;
}

std::int64_t Grid::Index(const int* multi) const {
  std::int64_t k = 0;
  for (int d = 0; d < dim(); ++d) k += strides_[d] * multi[d];
  return k;
}

void Grid::Multi(std::int64_t index, int* multi) const {
  for (int d = 0; d < dim(); ++d) {
    multi[d] = static_cast<int>(index / strides_[d]);
    index -= static_cast<std::int64_t>(multi[d]) * strides_[d];
  }
}

void Grid::Point(std::int64_t index, double* x) const {
  for (int d = 0; d < dim(); ++d) {
    const int i = static_cast<int>(index / strides_[d]);
    index -= static_cast<std::int64_t>(i) * strides_[d];
    x[d] = axes_[d].node(i);
  }
}

int Grid::OutsideFace(const double* x) const {
  for (int d = 0; d < dim(); ++d) {
    const Axis& a = axes_[d];
    if (a.periodic) continue;
    if (x[d] < a.lo) return 2 * d;
    if (x[d] > a.hi) return 2 * d + 1;
  }
  return -1;
}

void Grid::Wrap(double* x) const {
  for (int d = 0; d < dim(); ++d) {
    const Axis& a = axes_[d];
    if (!a.periodic) continue;
    const double period = a.hi - a.lo;
    double t = std::fmod(x[d] - a.lo, period);
    if (t < 0) t += period;
    if (t >= period) t = 0;  // fmod rounding
    x[d] = a.lo + t;
  }
}

void Grid::AxisCell(int d, double x, int* i0, int* i1, double* f) const {
  const Axis& a = axes_[d];
  const double t = (x - a.lo) / a.spacing();
  int b = static_cast<int>(std::floor(t));
  if (a.periodic) {
    const double fr = t - b;
    b %= a.n;
    if (b < 0) b += a.n;
    *i0 = b;
    *i1 = (b + 1) % a.n;
    *f = std::clamp(fr, 0.0, 1.0);
  } else {
    b = std::clamp(b, 0, a.n - 2);
    *i0 = b;
    *i1 = b + 1;
    *f = std::clamp(t - b, 0.0, 1.0);
  }
}

void Grid::Stencil(const double* x, std::int32_t* idx, double* w) const {
  const int n = dim();
  std::array<int, kMaxDim> i0, i1;
  std::array<double, kMaxDim> f;
  for (int d = 0; d < n; ++d) AxisCell(d, x[d], &i0[d], &i1[d], &f[d]);
  std::array<std::int64_t, kMaxStencil> off;
  StencilFromCell(i0.data(), i1.data(), f.data(), off.data(), w);
  for (int k = 0; k < stencil_size(); ++k) idx[k] = static_cast<std::int32_t>(off[k]);
}

void Grid::StencilFromCell(const int* i0, const int* i1, const double* f, std::int64_t* idx,
                           double* w) const {
  const int n = dim();
  if (interp_ == Interpolation::kMultilinear) {
    const int corners = 1 << n;
    for (int c = 0; c < corners; ++c) {
      std::int64_t k = 0;
      double weight = 1;
      for (int d = 0; d < n; ++d) {
        const bool up = (c >> d) & 1;
        k += strides_[d] * (up ? i1[d] : i0[d]);
        weight *= up ? f[d] : 1.0 - f[d];
      }
      idx[c] = k;
      w[c] = weight;
    }
    return;
  }
  // Kuhn simplex: walk from the base corner along axes in order of decreasing f.
  std::array<int, kMaxDim> order;
  std::iota(order.begin(), order.begin() + n, 0);
  std::stable_sort(order.begin(), order.begin() + n, [&](int a, int b) { return f[a] > f[b]; });
  std::int64_t k = 0;
  for (int d = 0; d < n; ++d) k += strides_[d] * i0[d];
  idx[0] = k;
  w[0] = 1.0 - f[order[0]];
  for (int s = 0; s < n; ++s) {
    const int d = order[s];
    k += strides_[d] * (i1[d] - i0[d]);
    idx[s + 1] = k;
    w[s + 1] = (s + 1 < n) ? f[d] - f[order[s + 1]] : f[d];
  }
}

double Grid::Interpolate(const double* x, const double* values) const {
  std::array<std::int32_t, kMaxStencil> idx;
  std::array<double, kMaxStencil> w;
  Stencil(x, idx.data(), w.data());
  double s = 0;
  for (int k = 0; k < stencil_size(); ++k) s += w[k] * values[idx[k]];
  return s;
}

}  // namespace frdp
