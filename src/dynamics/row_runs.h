// Run-length codes along the rows of a translation-invariant table (dynamics/table_layout.h,
// TableLayout::NodeAt): for each of `sequences` sequences (a sub-node and action, or a
// sub-node) the rows r = 0 … rows-1 carry a small code, 0 almost everywhere; RowRuns keeps
// the runs of equal non-zero code, sorted, as CSR. The table holds its pair classes (code =
// PairClass, per (s, a)) and node kinds (code = NodeKind, per s) this way where the
// drift-free axes lead, and the column sweep (solve/column_sweep.h) reads the same runs as
// its sink and terminal runs.
//
//   RowRuns runs = ScanRowRuns(S, R, A, [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
//     for (int a = 0; a < A; ++a) c[a] = code_of(s, r, a);  // sequence s · A + a
//   });
//   runs.At(s * A + a, r);                                    // the code, 0 outside every run
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "common/error.h"

namespace frdp {

struct RowRuns {
  // Sequence q's runs are j in [ptr[q], ptr[q+1]): rows [begin[j], end[j]) of code code[j].
  std::vector<std::int32_t> ptr, begin, end;
  std::vector<std::uint8_t> code;

  std::int64_t sequences() const { return ptr.empty() ? 0 : std::int64_t(ptr.size()) - 1; }
  std::int64_t runs() const { return static_cast<std::int64_t>(begin.size()); }
  /// Bytes held: 9 per run, 4 per sequence (and one).
  double bytes() const { return 9.0 * double(runs()) + 4.0 * double(ptr.size()); }
  /// The code of row r of sequence q: that of the run containing r, else 0 (binary search).
  std::uint8_t At(std::int64_t q, std::int64_t r) const {
    std::int32_t lo = ptr[q], hi = ptr[q + 1];  // the first run with begin > r is in [lo, hi]
    while (lo < hi) {
      const std::int32_t mid = lo + (hi - lo) / 2;
      if (begin[mid] <= r) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    return lo > ptr[q] && end[lo - 1] > r ? code[lo - 1] : 0;
  }
};

/// The runs of codes(s, r, out) — which writes the codes of sequences s · per … s · per +
/// per - 1 at row r — for columns s < columns and rows r < rows. Two passes (count, fill),
/// each thread owning a contiguous range of columns and visiting rows in order (node order
/// where the drift-free axes lead: i = r · columns + s). `before_fill(runs)`, called with the
/// count before anything is allocated for the runs, may throw (a memory refusal).
template <typename Codes>
RowRuns ScanRowRuns(std::int64_t columns, std::int64_t rows, int per, const Codes& codes,
                    const std::function<void(std::int64_t)>& before_fill = {}) {
  FRDP_THROW_UNLESS(rows < std::numeric_limits<std::int32_t>::max(),
                    Str("run-length codes: ", rows, " rows do not fit in int32"));
  const std::int64_t Q = columns * per;
  RowRuns out;
  out.ptr.assign(Q + 1, 0);
  struct Open {
    std::uint8_t code = 0;
    std::int32_t start = 0;
  };
  std::vector<Open> open(Q);
  std::vector<std::int32_t> fill_at;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      std::int64_t total = 0;
      for (std::int64_t q = 0; q < Q; ++q) total += out.ptr[q + 1];
      FRDP_THROW_UNLESS(total < std::numeric_limits<std::int32_t>::max(),
                        Str("run-length codes: ", total, " runs do not fit in int32"));
      if (before_fill) before_fill(total);
      for (std::int64_t q = 0; q < Q; ++q) out.ptr[q + 1] += out.ptr[q];
      out.begin.resize(total);
      out.end.resize(total);
      out.code.resize(total);
      fill_at.assign(out.ptr.begin(), out.ptr.end() - 1);
      std::fill(open.begin(), open.end(), Open{});
    }
#pragma omp parallel
    {
      const int nt = omp_get_num_threads(), me = omp_get_thread_num();
      const std::int64_t s_lo = columns * me / nt, s_hi = columns * (me + 1) / nt;
      std::vector<std::uint8_t> c(per);
      for (std::int64_t r = 0; r <= rows; ++r) {
        for (std::int64_t s = s_lo; s < s_hi; ++s) {
          if (r < rows) {
            codes(s, r, c.data());
          } else {
            std::fill(c.begin(), c.end(), std::uint8_t{0});
          }
          for (int k = 0; k < per; ++k) {
            const std::int64_t q = s * per + k;
            Open& o = open[q];
            if (c[k] == o.code) continue;
            if (o.code) {  // close the open run at r
              if (pass == 0) {
                ++out.ptr[q + 1];
              } else {
                const std::int32_t j = fill_at[q]++;
                out.begin[j] = o.start;
                out.end[j] = static_cast<std::int32_t>(r);
                out.code[j] = o.code;
              }
            }
            o.code = c[k];
            o.start = static_cast<std::int32_t>(r);
          }
        }
      }
    }
  }
  return out;
}

}  // namespace frdp
