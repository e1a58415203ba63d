// The column kernel of the risky-Bellman sweep (solve/column_sweep.h), included by one
// translation unit per instruction set (column_kernel_{generic,avx2,avx512}.cpp), each
// compiled with its own -m flags and defining FRDP_COLUMN_KERNEL_NAME. Everything here has
// internal linkage and uses raw pointers only: no inline function of a shared header may be
// emitted from a TU built with wider instructions than the machine has (the linker would
// keep one copy of it for every caller).
#include <cstdint>

#include "grid/limits.h"
#include "solve/column_kernel.h"

namespace {

using frdp::internal::ColumnKernelArgs;
using std::int32_t;
using std::int64_t;

inline double Max(double a, double b) { return a > b ? a : b; }
inline double Min(double a, double b) { return a < b ? a : b; }

// acc[r] = max(acc[r], Σ_k w_k c_k[r]) for r in [lo, hi): the expected Q of one action on a
// run of rows whose pairs all use the stencil.
template <int K, typename T>
inline void SegmentExpected(double* __restrict acc, const T* const* c, const double* w,
                            int64_t lo, int64_t hi) {
  const T* __restrict p[K];
  double ww[K];
  for (int k = 0; k < K; ++k) {
    p[k] = c[k];
    ww[k] = w[k];
  }
#pragma GCC ivdep
  for (int64_t r = lo; r < hi; ++r) {
    double q = ww[0] * double(p[0][r]);
    for (int k = 1; k < K; ++k) q += ww[k] * double(p[k][r]);
    acc[r] = Max(acc[r], q);
  }
}

template <typename T>
inline void SegmentExpectedAnyK(double* __restrict acc, const T* const* c, const double* w, int K,
                                int64_t lo, int64_t hi) {
  for (int64_t r = lo; r < hi; ++r) {
    double q = w[0] * double(c[0][r]);
    for (int k = 1; k < K; ++k) q += w[k] * double(c[k][r]);
    acc[r] = Max(acc[r], q);
  }
}

// Sure semantics: Q = min(1, min over the stencil's positive-weight entries); the plan lists
// those entries first and repeats the first one into the remaining slots (min is idempotent).
template <int K, typename T>
inline void SegmentSure(double* __restrict acc, const T* const* c, int64_t lo, int64_t hi) {
  const T* __restrict p[K];
  for (int k = 0; k < K; ++k) p[k] = c[k];
#pragma GCC ivdep
  for (int64_t r = lo; r < hi; ++r) {
    double q = 1.0;
    for (int k = 0; k < K; ++k) q = Min(q, double(p[k][r]));
    acc[r] = Max(acc[r], q);
  }
}

template <typename T>
inline void SegmentSureAnyK(double* __restrict acc, const T* const* c, int K, int64_t lo,
                            int64_t hi) {
  for (int64_t r = lo; r < hi; ++r) {
    double q = 1.0;
    for (int k = 0; k < K; ++k) q = Min(q, double(c[k][r]));
    acc[r] = Max(acc[r], q);
  }
}

// Rows [lo, hi) whose stencil crosses the seam of the trailing periodic axis (P nodes):
// entry k of row r reads c_k[r] or, where r % P + step_k >= P, c_k[r - P].
template <typename T>
inline void SegmentWrapped(double* __restrict acc, const T* const* c, const double* w,
                           const int32_t* step, int K, bool sure, int64_t P, int64_t lo,
                           int64_t hi) {
  for (int64_t r = lo; r < hi; ++r) {
    const int64_t m = r % P;
    double q = sure ? 1.0 : 0.0;
    for (int k = 0; k < K; ++k) {
      const double v = double(c[k][m + step[k] >= P ? r - P : r]);
      q = sure ? Min(q, v) : q + w[k] * v;
    }
    acc[r] = Max(acc[r], q);
  }
}

inline void SegmentConstant(double* __restrict acc, double v, int64_t lo, int64_t hi) {
#pragma GCC ivdep
  for (int64_t r = lo; r < hi; ++r) acc[r] = Max(acc[r], v);
}

template <int K, bool kSure, typename T>
inline void Segment(double* acc, const T* const* c, const double* w, int Kr, int64_t lo,
                    int64_t hi) {
  if (lo >= hi) return;
  if constexpr (K == 0) {
    if (kSure) {
      SegmentSureAnyK(acc, c, Kr, lo, hi);
    } else {
      SegmentExpectedAnyK(acc, c, w, Kr, lo, hi);
    }
  } else if constexpr (kSure) {
    SegmentSure<K, T>(acc, c, lo, hi);
  } else {
    SegmentExpected<K, T>(acc, c, w, lo, hi);
  }
}

// Rows per chunk: all actions of one column are applied to a chunk of rows before the next
// chunk, so that the chunk's source columns (about 2 KB each, a dozen of them) stay in L1
// across the actions instead of streaming from L2 once per action. Each chunk is written
// when done: in Gauss–Seidel (out_col in place) later chunks of the column read it.
constexpr int64_t kRowChunk = 256;

// In: the type of the values read (double, or float in a float32 sweep); Out: the type of the
// values written (out_col). Q is computed in double either way; a float32 output is rounded
// to nearest, and the change returned is that of the stored value.
template <int K, bool kSure, typename In, typename Out>
double Column(const ColumnKernelArgs& p, double gamma, int64_t s, const In* cur, const In* prev,
              int64_t blk_lo, int64_t blk_hi, Out* out_col, double* acc) {
  const int64_t R = p.rows;
  const int Kr = p.K;
  const In* c[frdp::kMaxStencil];
  const In* old = cur + s * p.stride;
  const bool in_place = static_cast<const void*>(out_col) == static_cast<const void*>(old);
  double lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const int64_t chunks = (R + kRowChunk - 1) / kRowChunk;
  const int32_t t_lo = p.term_ptr[s], t_hi = p.term_ptr[s + 1];
  for (int64_t ci = 0; ci < chunks; ++ci) {
    const int64_t r0 = (p.reverse ? chunks - 1 - ci : ci) * kRowChunk;
    const int64_t r1 = R < r0 + kRowChunk ? R : r0 + kRowChunk;
    // A chunk of terminal rows only keeps its values: nothing to compute. The terminal runs
    // are disjoint and sorted, so only the last one beginning at or before r0 can cover the
    // chunk (binary search; no <algorithm> in this per-ISA file).
    int32_t lo = t_lo, hi = t_hi;  // first run with begin > r0 is in [lo, hi]
    while (lo < hi) {
      const int32_t mid = lo + (hi - lo) / 2;
      if (p.term_begin[mid] <= r0) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    if (lo > t_lo && p.term_end[lo - 1] >= r1) {
      if (!in_place)
        for (int64_t q = r0; q < r1; ++q) out_col[q] = static_cast<Out>(old[q]);
      continue;
    }
    for (int64_t r = r0; r < r1; ++r) acc[r] = -1.0 / 0.0;
    for (int a = 0; a < p.num_actions; ++a) {
      const int64_t e = s * p.num_actions + a;
      const int32_t* col = (kSure ? p.sure_col : p.col) + e * Kr;
      const int32_t* row = (kSure ? p.sure_row : p.row) + e * Kr;
      for (int k = 0; k < Kr; ++k) {
        const In* base = (col[k] >= blk_lo && col[k] < blk_hi) ? cur : prev;
        c[k] = base + static_cast<int64_t>(col[k]) * p.stride + row[k];
      }
      const double* w = p.w + e * Kr;
      int64_t pos = r0;
      for (int32_t j = p.run_ptr[e]; j < p.run_ptr[e + 1]; ++j) {
        if (p.run_begin[j] >= r1) break;
        const int64_t b = p.run_begin[j] > r0 ? p.run_begin[j] : r0;
        const int64_t en = p.run_end[j] < r1 ? p.run_end[j] : r1;
        if (en <= b) continue;
        Segment<K, kSure, In>(acc, c, w, Kr, pos, b);
        if (p.run_cls[j] == 3) {
          const int32_t* step = (kSure ? p.sure_step : p.step) + e * Kr;
          SegmentWrapped(acc, c, w, step, Kr, kSure, p.period, b, en);
        } else {
          SegmentConstant(acc, p.sink_value[p.run_cls[j]], b, en);
        }
        pos = en;
      }
      Segment<K, kSure, In>(acc, c, w, Kr, pos, r1);
    }
    // The chunk's new values: terminal rows keep theirs, the others take γ max_a Q; written
    // at once (in place for Gauss–Seidel, so later chunks of this column read them).
    for (int64_t r = r0; r < r1; ++r) acc[r] *= gamma;
    for (int32_t j = p.term_ptr[s]; j < p.term_ptr[s + 1]; ++j) {
      const int64_t b = p.term_begin[j] > r0 ? p.term_begin[j] : r0;
      const int64_t en = p.term_end[j] < r1 ? p.term_end[j] : r1;
      for (int64_t r = b; r < en; ++r) acc[r] = double(old[r]);
    }
    if constexpr (sizeof(Out) < sizeof(double)) {
#pragma GCC ivdep
      for (int64_t r = r0; r < r1; ++r) acc[r] = double(static_cast<Out>(acc[r]));
    }
    // max |new - old| in 8 lanes (a form the vectoriser takes without -ffast-math).
    int64_t r = r0;
    for (; r + 8 <= r1; r += 8)
      for (int l = 0; l < 8; ++l)
        lane[l] = Max(lane[l], __builtin_fabs(acc[r + l] - double(old[r + l])));
    for (; r < r1; ++r) lane[0] = Max(lane[0], __builtin_fabs(acc[r] - double(old[r])));
    for (int64_t q = r0; q < r1; ++q) out_col[q] = static_cast<Out>(acc[q]);
  }
  double change = 0;
  for (int l = 0; l < 8; ++l) change = Max(change, lane[l]);
  return change;
}

template <bool kSure, typename In, typename Out>
double ColumnAnySize(const ColumnKernelArgs& p, double gamma, int64_t s, const In* cur,
                     const In* prev, int64_t blk_lo, int64_t blk_hi, Out* out_col, double* acc) {
  switch (p.K) {
    case 1: return Column<1, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 2: return Column<2, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 3: return Column<3, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 4: return Column<4, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 5: return Column<5, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 7: return Column<7, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    case 8: return Column<8, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
    default: return Column<0, kSure, In, Out>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
  }
}

template <typename In, typename Out>
double Dispatch(const ColumnKernelArgs& p, double gamma, int64_t s, const In* cur, const In* prev,
                int64_t blk_lo, int64_t blk_hi, Out* out_col, double* acc) {
  return p.sure ? ColumnAnySize<true>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc)
                : ColumnAnySize<false>(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
}

}  // namespace

#define FRDP_KERNEL_CAT2(a, b) a##b
#define FRDP_KERNEL_CAT(a, b) FRDP_KERNEL_CAT2(a, b)

namespace frdp::internal {

double FRDP_COLUMN_KERNEL_NAME(const ColumnKernelArgs& p, double gamma, std::int64_t s,
                               const double* cur, const double* prev, std::int64_t blk_lo,
                               std::int64_t blk_hi, double* out_col, double* acc) {
  return Dispatch(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
}

double FRDP_KERNEL_CAT(FRDP_COLUMN_KERNEL_NAME, F32)(const ColumnKernelArgs& p, double gamma,
                                                     std::int64_t s, const float* cur,
                                                     const float* prev, std::int64_t blk_lo,
                                                     std::int64_t blk_hi, float* out_col,
                                                     double* acc) {
  return Dispatch(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
}

double FRDP_KERNEL_CAT(FRDP_COLUMN_KERNEL_NAME, F32To64)(const ColumnKernelArgs& p, double gamma,
                                                         std::int64_t s, const float* cur,
                                                         const float* prev, std::int64_t blk_lo,
                                                         std::int64_t blk_hi, double* out_col,
                                                         double* acc) {
  return Dispatch(p, gamma, s, cur, prev, blk_lo, blk_hi, out_col, acc);
}

}  // namespace frdp::internal
