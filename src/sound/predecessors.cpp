#include "sound/predecessors.h"

#include <omp.h>

#include <cmath>
#include <limits>
#include <numeric>

#include "common/error.h"
#include "common/memory.h"

namespace frdp::sound {

RangeCache::RangeCache(const Grid& grid, const CellImages& images)
    : dim_(grid.dim()), moves_(images.num_moves()) {
  const std::int64_t keys = images.num_keys(), cells = grid.size();
  if (keys >= cells) return;
  const int n = dim_, A = moves_;
  std::vector<std::int64_t> first(keys, -1);  // a cell of each key: coordinate 0 where drift-free
  for (std::int64_t c = 0; c < cells; ++c) {
    const std::int64_t k = images.Key(c);
    if (first[k] < 0) first[k] = c;
  }
  range_.resize(static_cast<std::size_t>(keys) * A * n);
  finite_.assign(static_cast<std::size_t>(keys) * A, 0);
  int mismatches = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : mismatches)
  for (std::int64_t k = 0; k < keys; ++k) {
    double lo[kMaxDim], hi[kMaxDim];
    int m[kMaxDim];
    grid.Multi(first[k], m);
    const double* rel = images.RelativeBoxes(first[k]);
    for (int a = 0; a < A; ++a) {
      images.Image(first[k], a, lo, hi);
      CellRange* r = &range_[(static_cast<std::size_t>(k) * A + a) * n];
      finite_[static_cast<std::size_t>(k) * A + a] = std::isfinite(lo[0]);
      if (!std::isfinite(lo[0])) continue;  // never enumerated (bracket.cpp skips it too)
      for (int d = 0; d < n; ++d) {
        const Axis& ax = grid.axis(d);
        if (!images.drift_free(d)) {
          r[d] = CellsMet(ax, lo[d], hi[d]);
          continue;
        }
        const CellRange u = CellsMetUnclipped(ax, lo[d], hi[d]);
        r[d] = {u.j0 - m[d], u.j1 - m[d]};
        // Node i's own range (as the bracket's enumeration computes it: node + relative box)
        // against i + [o0, o1].
        const double rlo = rel[a * 4 * n + d], rhi = rel[a * 4 * n + n + d];
        // Node i computes q = (x_i + rel − lo)/h ∓ (1/2 + slack) = i + q0 + e_i with q0 that of
        // rel/h and |e_i| a few ulps of (|lo|, |hi|, |rel|)/h + n; unless an end of [q0]
        // lies within a thousand times that of an integer, ceil and floor give i + those
        // of q0 at every node, and the loop is not needed.
        const double h = ax.spacing();
        const double big = std::max(std::abs(ax.lo), std::abs(ax.hi)) +
                           std::max(std::abs(rlo), std::abs(rhi));
        const double tol = 1e3 * std::numeric_limits<double>::epsilon() * (big / h + ax.n + 1);
        auto near = [tol](double q) { return std::abs(q - std::round(q)) <= tol; };
        if (!near(rlo / h - 0.5 - kCellSlack) && !near(rhi / h + 0.5 + kCellSlack)) continue;
        for (int i = 0; i < ax.n; ++i) {
          const double x = ax.node(i);
          const CellRange got = CellsMet(ax, x + rlo, x + rhi);
          CellRange want{i + r[d].j0, i + r[d].j1};
          if (!ax.periodic) {
            want.j0 = std::max(want.j0, 0);
            want.j1 = std::min(want.j1, ax.n - 1);
            if (got.j1 < got.j0 && want.j1 < want.j0) continue;
          }
          mismatches += got.j0 != want.j0 || got.j1 != want.j1;
        }
      }
    }
  }
  offsets_exact_ = mismatches == 0;
}

double RangeCache::EstimateBytes(const Grid& grid, const CellImages& images) {
  if (images.num_keys() >= grid.size()) return 0;
  return static_cast<double>(images.num_keys()) * images.num_moves() *
             (grid.dim() * sizeof(CellRange) + 1) +
         images.num_keys() * 8.0;
}

namespace {

// Bytes per entry before the runs are formed (δ, move, the offsets), and per run (δ, the
// offsets, the bit set).
double EntryBytes(int free_axes) { return 8 + 4 + 4.0 * free_axes; }
double RunBytes(int free_axes, int words) { return 8 + 4.0 * free_axes + 8.0 * words; }

}  // namespace

double InvariantPredecessors::EstimateBytes(const Grid& grid, const CellImages& images) {
  int nf = 0;
  for (int d = 0; d < grid.dim(); ++d) nf += images.drift_free(d);
  const int words = (images.num_moves() + 63) / 64;
  // Per (key, move) at most max_cells_met target cells, and on a drift-free axis offsets
  // clipped to ±(n − 1): at most twice that axis' count; the entries, their sort order and
  // at most as many runs, and the one-step runs (grown by push_back: twice their size).
  const double per = static_cast<double>(images.max_cells_met()) * std::pow(2.0, nf);
  const double all = static_cast<double>(images.num_keys()) * images.num_moves() * per;
  return all * (EntryBytes(nf) + 8 + RunBytes(nf, words) + 2 * RunBytes(nf, 0)) +
         2.0 * (images.num_keys() + 1) * 8;
}

InvariantPredecessors::InvariantPredecessors(const Grid& grid, const CellImages& images,
                                             const RangeCache& ranges,
                                             std::uint64_t memory_limit)
    : images_(images), words_((images.num_moves() + 63) / 64) {
  FRDP_ASSERT(!ranges.empty() && ranges.offsets_exact());
  const int n = grid.dim(), A = images.num_moves();
  const std::int64_t keys = images.num_keys();
  for (int d = 0; d < n; ++d)
    if (images.drift_free(d)) {
      free_.push_back({grid.stride(d), grid.axis(d).n, grid.axis(d).periodic});
      wraps_ = wraps_ || grid.axis(d).periodic;
    }
  const int nf = static_cast<int>(free_.size());
  std::vector<std::uint64_t> single(words_, 0);  // the bit set of the one-step moves
  for (int a = 0; a < A; ++a)
    if (images.hold(a) == 1) single[a / 64] |= std::uint64_t{1} << (a % 64);

  // Calls emit(t, δ, move, o) for every entry of source key k and move a.
  auto entries_of = [&](std::int64_t k, int a, auto&& emit) {
    if (!ranges.finite(k, a)) return;
    const CellRange* r = ranges.Ranges(k, a);
    int lo[kMaxDim], count[kMaxDim], s[kMaxDim], pos[kMaxDim];
    for (int d = 0; d < n; ++d) {
      const Axis& ax = grid.axis(d);
      const std::int64_t ks = images.key_stride(d);
      s[d] = ks ? static_cast<int>(k / ks % ax.n) : 0;
      if (!images.drift_free(d)) {
        lo[d] = r[d].j0;
        count[d] = r[d].count(ax);
      } else if (ax.periodic) {
        lo[d] = r[d].j0;
        count[d] = std::min(r[d].j1 - r[d].j0 + 1, ax.n);
      } else {  // offsets beyond ±(n − 1) reach no cell from any node
        lo[d] = std::max(r[d].j0, -(ax.n - 1));
        count[d] = std::min(r[d].j1, ax.n - 1) - lo[d] + 1;
      }
      if (count[d] <= 0) return;
      pos[d] = 0;
    }
    std::int32_t o[kMaxDim];
    while (true) {
      std::int64_t t = 0, delta = 0;
      int q = 0;
      for (int d = 0; d < n; ++d) {
        const Axis& ax = grid.axis(d);
        const int v = lo[d] + pos[d];
        if (images.drift_free(d)) {
          o[q++] = v;
          delta -= static_cast<std::int64_t>(v) * grid.stride(d);
        } else {
          const int td = ax.periodic ? (v % ax.n + ax.n) % ax.n : v;
          t += td * images.key_stride(d);
          delta += static_cast<std::int64_t>(s[d] - td) * grid.stride(d);
        }
      }
      emit(t, delta, a, o);
      int d = n - 1;
      for (; d >= 0; --d) {
        if (++pos[d] < count[d]) break;
        pos[d] = 0;
      }
      if (d < 0) return;
    }
  };

  // Count per target key.
  std::vector<std::int64_t> count(keys + 1, 0);
  for (std::int64_t k = 0; k < keys; ++k)
    for (int a = 0; a < A; ++a)
      entries_of(k, a, [&](std::int64_t t, std::int64_t, int, const std::int32_t*) { ++count[t + 1]; });
  std::partial_sum(count.begin(), count.end(), count.begin());
  entries_ = count[keys];
  const double ne = static_cast<double>(entries_);
  RequireMemory(Str("the sound bracket's invariant predecessor lists on grid '", grid.name(), "'"),
                ne * (EntryBytes(nf) + 8 + RunBytes(nf, words_) + 2 * RunBytes(nf, 0)),
                memory_limit);

  // Fill unsorted, then sort each key's entries by (δ, o, move); a run is a stretch of equal
  // (δ, o).
  std::vector<std::int64_t> delta(entries_);
  std::vector<std::int32_t> move(entries_), off(entries_ * nf);
  {
    std::vector<std::int64_t> at(count.begin(), count.end() - 1);
    for (std::int64_t k = 0; k < keys; ++k)
      for (int a = 0; a < A; ++a)
        entries_of(k, a, [&](std::int64_t t, std::int64_t d, int m, const std::int32_t* o) {
          const std::int64_t e = at[t]++;
          delta[e] = d;
          move[e] = m;
          std::copy(o, o + nf, &off[e * nf]);
        });
  }
  auto same_run = [&](std::int64_t x, std::int64_t y) {
    return delta[x] == delta[y] && std::equal(&off[x * nf], &off[x * nf] + nf, &off[y * nf]);
  };
  std::vector<std::int64_t> order(entries_), runs(keys + 1, 0);
  std::iota(order.begin(), order.end(), 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t t = 0; t < keys; ++t) {
    std::int64_t* b = order.data() + count[t];
    std::int64_t* e = order.data() + count[t + 1];
    std::sort(b, e, [&](std::int64_t x, std::int64_t y) {
      if (delta[x] != delta[y]) return delta[x] < delta[y];
      for (int q = 0; q < nf; ++q)
        if (off[x * nf + q] != off[y * nf + q]) return off[x * nf + q] < off[y * nf + q];
      return move[x] < move[y];
    });
    for (std::int64_t* x = b; x < e; ++x) runs[t + 1] += x == b || !same_run(*x, x[-1]);
  }
  std::partial_sum(runs.begin(), runs.end(), runs.begin());
  all_.offset = runs;
  all_.delta.resize(runs[keys]);
  all_.off.resize(runs[keys] * nf);
  bits_.assign(runs[keys] * words_, 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::int64_t t = 0; t < keys; ++t) {
    std::int64_t r = runs[t] - 1;
    for (std::int64_t i = count[t]; i < count[t + 1]; ++i) {
      const std::int64_t x = order[i];
      if (i == count[t] || !same_run(x, order[i - 1])) {
        ++r;
        all_.delta[r] = delta[x];
        std::copy(&off[x * nf], &off[x * nf] + nf, &all_.off[r * nf]);
      }
      bits_[r * words_ + move[x] / 64] |= std::uint64_t{1} << (move[x] % 64);
    }
  }
  // The runs with a one-step move, for the outer region.
  auto has_single = [&](std::int64_t r) {
    for (int w = 0; w < words_; ++w)
      if (bits_[r * words_ + w] & single[w]) return true;
    return false;
  };
  single_.offset.assign(keys + 1, 0);
  for (std::int64_t t = 0; t < keys; ++t) {
    single_.offset[t + 1] = single_.offset[t];
    for (std::int64_t r = all_.offset[t]; r < all_.offset[t + 1]; ++r) {
      if (!has_single(r)) continue;
      ++single_.offset[t + 1];
      single_.delta.push_back(all_.delta[r]);
      single_.off.insert(single_.off.end(), &all_.off[r * nf], &all_.off[r * nf] + nf);
    }
  }
}

}  // namespace frdp::sound
