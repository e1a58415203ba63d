#include "dynamics/shifted_paths.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

#include "common/error.h"

namespace frdp {

ShiftedPaths::ShiftedPaths(const ContinuousModel& model, const Grid& grid,
                           const std::vector<int>& drift_free, std::int64_t num_flows, bool prune)
    : model_(model),
      grid_(grid),
      n_(grid.dim()),
      nc_(model.num_constraints()),
      df_(drift_free),
      paths_(num_flows),
      source_(num_flows, -1) {
  FRDP_ASSERT(nc_ <= 32);
  is_df_.assign(n_, false);
  stride_.assign(df_.size(), 1);
  for (int j = static_cast<int>(df_.size()) - 1; j >= 0; --j) {
    is_df_[df_[j]] = true;
    stride_[j] = num_shifts_;
    num_shifts_ *= grid.axis(df_[j]).n;
  }
  if (!prune || df_.empty() || nc_ == 0 || num_flows == 0) return;
  try {
    bounds_ = model.interval_bounds();
  } catch (const UserError&) {  // a model file whose expressions have no enclosure
    bounds_ = nullptr;
  }
  if (!bounds_) return;
  words_ = BytesPerFlow(num_shifts_) / 8;
  bits_.assign(static_cast<std::size_t>(num_flows * words_), 0);
}

void ShiftedPaths::Finish(std::int64_t f, std::int64_t source, const double* x0) {
  source_[f] = source;
  if (!pruning()) return;
  const std::vector<double>& path = paths_[source];
  std::uint64_t* bits = &bits_[static_cast<std::size_t>(f * words_)];
  std::fill(bits, bits + words_, 0);
  const std::size_t m = path.size() / n_;
  if (m < 2) return;  // the check reads every point but the last: none here
  const int ndf = static_cast<int>(df_.size());
  // The box of the checked points: relative on the drift-free axes, absolute (as the check
  // computes them, wrapped) on the others.
  std::array<double, kMaxDim> plo, phi, xp;
  plo.fill(std::numeric_limits<double>::infinity());
  phi.fill(-std::numeric_limits<double>::infinity());
  bool finite = true;
  for (std::size_t j = 0; j + 1 < m; ++j) {
    const double* p = &path[j * n_];
    for (int d = 0; d < n_; ++d) xp[d] = x0[d] + p[d];
    grid_.Wrap(xp.data());
    for (int d = 0; d < n_; ++d) {
      const double v = is_df_[d] ? p[d] : xp[d];
      finite &= std::isfinite(v);
      plo[d] = std::min(plo[d], v);
      phi[d] = std::max(phi[d], v);
    }
  }
  auto set = [&](std::int64_t s) { bits[s >> 6] |= std::uint64_t{1} << (s & 63); };
  if (!finite) {
    for (std::int64_t s = 0; s < num_shifts_; ++s) set(s);
    return;
  }
  std::array<double, kMaxDim> blo, bhi;
  for (int d = 0; d < n_; ++d) {
    blo[d] = plo[d];
    bhi[d] = phi[d];
  }
  // Every shift of the block [lo, hi] (inclusive node indices per drift-free axis).
  auto mark_all = [&](const std::array<int, kMaxDim>& lo, const std::array<int, kMaxDim>& hi) {
    std::array<int, kMaxDim> i = lo;
    while (true) {
      std::int64_t s = 0;
      for (int j = 0; j < ndf; ++j) s += i[j] * stride_[j];
      set(s);
      int j = ndf - 1;
      while (j >= 0 && i[j] == hi[j]) i[j] = lo[j], --j;
      if (j < 0) return;
      ++i[j];
    }
  };
  // Bisection; `alive`: the constraints not yet proven safe on an enclosing block.
  auto block = [&](auto& self, std::array<int, kMaxDim>& lo, std::array<int, kMaxDim>& hi,
                   std::uint32_t alive) -> void {
    for (int j = 0; j < ndf; ++j) {
      const Axis& ax = grid_.axis(df_[j]);
      if (ax.periodic) {
        blo[df_[j]] = ax.lo;
        bhi[df_[j]] = ax.hi;
      } else {
        blo[df_[j]] = ax.node(lo[j]) + plo[df_[j]];
        bhi[df_[j]] = ax.node(hi[j]) + phi[df_[j]];
      }
    }
    for (int i = 0; i < nc_; ++i) {
      if (!(alive >> i & 1)) continue;
      double clo, chi;
      bounds_->ConstraintEnclosureOf(i, blo.data(), bhi.data(), &clo, &chi);
      if (chi < -kMargin * std::max(1.0, std::abs(clo))) alive &= ~(1u << i);  // NaN: kept
    }
    if (alive == 0) return;
    // A block whose exact checks cost less than about one more enclosure is kept whole.
    std::int64_t size = 1;
    for (int j = 0; j < ndf; ++j) size *= hi[j] - lo[j] + 1;
    if (size * static_cast<std::int64_t>(m - 1) <= kLeafPoints) return mark_all(lo, hi);
    int split = -1;  // the non-periodic axis with the most shifts left
    for (int j = 0; j < ndf; ++j)
      if (!grid_.axis(df_[j]).periodic && hi[j] > lo[j] &&
          (split < 0 || hi[j] - lo[j] > hi[split] - lo[split]))
        split = j;
    if (split < 0) return mark_all(lo, hi);
    const int bottom = lo[split], top = hi[split], mid = bottom + (top - bottom) / 2;
    hi[split] = mid;
    self(self, lo, hi, alive);
    hi[split] = top;
    lo[split] = mid + 1;
    self(self, lo, hi, alive);
    lo[split] = bottom;
  };
  std::array<int, kMaxDim> lo{}, hi{};
  for (int j = 0; j < ndf; ++j) hi[j] = grid_.axis(df_[j]).n - 1;
  block(block, lo, hi, nc_ == 32 ? ~0u : (1u << nc_) - 1);
}

bool ShiftedPaths::Meets(std::int64_t f, const double* x, const int* multi,
                         ModelWorkspace* ws) const {
  if (!MayMeet(f, multi)) return false;
  FRDP_ASSERT(source_[f] >= 0);
  const std::vector<double>& p = paths_[source_[f]];
  std::array<double, kMaxDim> xp;
  for (std::size_t j = 0; j + n_ < p.size(); j += n_) {
    for (int d = 0; d < n_; ++d) xp[d] = x[d] + p[j + d];
    grid_.Wrap(xp.data());
    if (model_.Violates(xp.data(), ws)) return true;
  }
  return false;
}

bool ShiftedPaths::MayMeet(std::int64_t f, const int* multi) const {
  if (!pruning()) return true;
  std::int64_t s = 0;
  for (std::size_t j = 0; j < df_.size(); ++j) s += multi[df_[j]] * stride_[j];
  return bits_[static_cast<std::size_t>(f * words_ + (s >> 6))] >> (s & 63) & 1;
}

std::int64_t ShiftedPaths::Candidates(std::int64_t f) const {
  if (!pruning()) return num_shifts_;
  std::int64_t c = 0;
  for (std::int64_t w = 0; w < words_; ++w) c += std::popcount(bits_[f * words_ + w]);
  return c;
}

}  // namespace frdp
