// The predecessors of a cell for the sound bracket (sound/bracket.h): the (cell, move) pairs
// p = c·A + move whose image meets it, in increasing p (the order the explicit CSR table of
// bracket.cpp keeps, on which the inner region's tie-breaks between equally short moves
// depend). Here without a stored table, where the images are translation invariant.
//
// CellImages keeps one relative image per key (the node's coordinates off the uniform
// drift-free axes, dynamics/table_layout.h's UniformDriftFreeAxes). For the cells c of one
// key the image of move a has, per axis d, the cells it meets (CellsMet):
//   off the drift-free axes  one range R_d(key, a), the same for every cell of the key;
//   on a drift-free axis     c_d + [o0_d, o1_d] (clipped to the axis, wrapped on a periodic
//                            one), an offset range of the node's own coordinate c_d.
// The second is checked, not assumed: CellsMet rounds (x_i + rel − lo)/h, whose rounding
// could differ between nodes where an image's edge lies within ~1e-15 of a cell face, so
// RangeCache compares the range of every node i with i + [o0, o1] for every (key, move) and
// drift-free axis; one mismatch and offsets_exact() is false (the bracket then builds the
// explicit table).
//
// With both, the predecessors of cell j with key t are the cells c = j + δ, with
//   δ = Σ_{d off} (s_d − t_d) stride_d − Σ_{d drift-free} o_d stride_d,
// over the entries (source key s, move a, offset o ∈ [o0, o1]) whose R_d(s, a) contain t_d:
// a list per target key t, kept sorted by (δ, move), which is increasing p for every j of the
// key (p = (j + δ)·A + move). An entry whose source coordinate j_d − o_d leaves a
// non-periodic axis has no source for this j and is skipped; on a periodic drift-free axis
// the source wraps, c is corrected by a period, and that cell's list is sorted before use.
// The list holds about cells-met entries per (key, move) — on acc-fine 200 k instead of the
// explicit table's 201 M — and the per-pair checks (tube safe, image not inside the goal, the
// cell not covered by the goal) are made by the bracket as the pairs are enumerated.
#pragma once

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "sound/cell_image.h"

namespace frdp::sound {

/// Per (key, move, axis) the cells the image meets: off the drift-free axes the range (as
/// CellsMet gives it) of every cell of the key; on a drift-free axis the offset range
/// [o0, o1] relative to the node's coordinate (unclipped). Empty (and offsets_exact() false)
/// when no axis is drift-free (every cell its own key).
class RangeCache {
 public:
  RangeCache(const Grid& grid, const CellImages& images);
  static double EstimateBytes(const Grid& grid, const CellImages& images);
  bool empty() const { return range_.empty(); }
  /// The ranges of key k, move a: dim entries.
  const CellRange* Ranges(std::int64_t key, int a) const {
    return &range_[(static_cast<std::size_t>(key) * moves_ + a) * dim_];
  }
  /// Every node's range on every drift-free axis is its offset range (checked node by node).
  bool offsets_exact() const { return offsets_exact_; }
  /// Whether (key, move) has a finite image (long holds without an enclosure do not).
  bool finite(std::int64_t key, int a) const {
    return finite_[static_cast<std::size_t>(key) * moves_ + a] != 0;
  }

 private:
  int dim_ = 0, moves_ = 0;
  std::vector<CellRange> range_;  // [(key · moves + move) · dim + axis]
  std::vector<std::uint8_t> finite_;
  bool offsets_exact_ = false;
};

/// The predecessor lists per target key (see above), as runs: one per source cell offset
/// (δ, o), with the bit set of the moves whose image meets the target (bit a % 64 of word
/// a / 64), so that the bracket can intersect it with a cell's own bit set of the pairs it
/// needs. Requires ranges.offsets_exact().
class InvariantPredecessors {
 public:
  /// Counts the entries, refuses (UserError naming the grid) if they would not fit in
  /// memory_limit bytes (0 = MemAvailable), then builds the lists.
  InvariantPredecessors(const Grid& grid, const CellImages& images, const RangeCache& ranges,
                        std::uint64_t memory_limit);
  /// An upper bound of the bytes the lists take (every (key, move) meeting
  /// images.max_cells_met() cells), for the run's estimate before anything is allocated.
  static double EstimateBytes(const Grid& grid, const CellImages& images);
  /// (source cell, move) entries the runs stand for, and the runs.
  std::int64_t entries() const { return entries_; }
  std::int64_t runs() const { return static_cast<std::int64_t>(all_.delta.size()); }
  /// 64-bit words of a move bit set.
  int words() const { return words_; }

  /// Buffers of ForEach across a periodic seam, reused between calls.
  struct Scratch {
    std::vector<std::pair<std::int64_t, std::int64_t>> sources;
    std::vector<std::uint64_t> merged;
  };
  /// Calls fn(c, bits) for every cell c with a move whose image meets cell j, in increasing
  /// c, bits (words() words) the set of those moves: fn's pairs c·A + a, a ascending, are
  /// then in increasing pair order.
  template <class Fn>
  void ForEach(std::int64_t j, Scratch& scratch, Fn&& fn) const {
    if (!wraps_) {
      Sources(all_, j, [&](std::int64_t c, std::int64_t e) { fn(c, &bits_[e * words_]); });
      return;
    }
    // Across a seam the sources are sorted by cell; two runs of one cell (offsets a period
    // apart, from different moves: their bit sets are disjoint) are merged.
    auto& order = scratch.sources;
    auto& merged = scratch.merged;
    order.clear();
    merged.resize(words_);
    const bool wrapped =
        Sources(all_, j, [&](std::int64_t c, std::int64_t e) { order.emplace_back(c, e); });
    const std::size_t m = order.size();
    if (wrapped) std::sort(order.begin(), order.end());
    for (std::size_t i = 0; i < m;) {
      std::fill(merged.begin(), merged.end(), 0);
      std::size_t k = i;
      for (; k < m && order[k].first == order[i].first; ++k)
        for (int w = 0; w < words_; ++w) merged[w] |= bits_[order[k].second * words_ + w];
      fn(order[i].first, merged.data());
      i = k;
    }
  }
  /// Calls fn(c) for every cell c with a one-step move (hold 1) whose image meets cell j
  /// (in no particular order; a cell may come more than once across a periodic seam).
  template <class Fn>
  void ForEachSingleStepSource(std::int64_t j, Fn&& fn) const {
    Sources(single_, j, [&](std::int64_t c, std::int64_t) { fn(c); });
  }

 private:
  struct FreeAxis {
    std::int64_t stride;
    int n;
    bool periodic;
  };
  // Runs per target key t: [offset[t], offset[t + 1]), sorted by (δ, o).
  struct Runs {
    std::vector<std::int64_t> offset, delta;  // δ = c − j
    std::vector<std::int32_t> off;            // the offsets o on the drift-free axes, per run
  };
  // fn(c, e) for each run e of j's key whose source c lies in the grid; returns whether a
  // source wrapped around a periodic axis.
  template <class Fn>
  bool Sources(const Runs& l, std::int64_t j, Fn&& fn) const {
    const std::int64_t t = images_.Key(j);
    int jd[kMaxDim];
    const int nf = static_cast<int>(free_.size());
    for (int q = 0; q < nf; ++q) jd[q] = static_cast<int>(j / free_[q].stride % free_[q].n);
    bool wrapped = false;
    for (std::int64_t e = l.offset[t]; e < l.offset[t + 1]; ++e) {
      std::int64_t c = j + l.delta[e];
      const std::int32_t* o = &l.off[static_cast<std::size_t>(e) * nf];
      bool inside = true;
      for (int q = 0; q < nf; ++q) {
        const int cd = jd[q] - o[q], n = free_[q].n;
        if (cd >= 0 && cd < n) continue;
        if (!free_[q].periodic) {
          inside = false;
          break;
        }
        c += static_cast<std::int64_t>((cd % n + n) % n - cd) * free_[q].stride;
        wrapped = true;
      }
      if (inside) fn(c, e);
    }
    return wrapped;
  }

  const CellImages& images_;
  int words_ = 1;
  bool wraps_ = false;
  std::int64_t entries_ = 0;
  std::vector<FreeAxis> free_;
  Runs all_;                         // every move
  std::vector<std::uint64_t> bits_;  // the moves of each run of all_, words_ per run
  Runs single_;                      // the runs of all_ with a one-step move
};

}  // namespace frdp::sound
