// The per-column kernel behind solve/column_sweep.h, compiled once per instruction set
// (column_kernel.inc); ColumnSweep picks one at run time. Internal interface.
#pragma once

#include <cstdint>

namespace frdp::internal {

// Raw views of a ColumnSweep plan. Values live transposed: column s (a sub-node) holds the
// `rows` nodes of that sub-node at Ft[s · stride + r], r = 0 … rows-1: i = r · sub_size + s
// when the drift-free axes lead (period = 0), and i = (r / P · sub_size + s) · P + r % P
// when a periodic drift-free axis of P = period nodes trails the sub-node axes.
struct ColumnKernelArgs {
  std::int64_t rows = 0, stride = 0;
  int num_actions = 0, K = 0;
  bool sure = false;
  bool reverse = false;  // visit a column's row chunks last to first
  // Per (s, a) and stencil entry k, at (s · num_actions + a) · K + k: source column and row
  // offset (node i + idx_k = (r + row) · sub_size + col) and weight. sure_col/sure_row list
  // the positive-weight entries first, the first one repeated into the remaining slots.
  const std::int32_t* col = nullptr;
  const std::int32_t* row = nullptr;
  const double* w = nullptr;
  const std::int32_t* sure_col = nullptr;
  const std::int32_t* sure_row = nullptr;
  // Trailing periodic axis (period P > 0): per entry, its step along that axis in [0, P]
  // (sure_step in sure_col's order). A row r of class PairClass::kWraps reads entry k at row
  // r + row_k - P when r % P + step_k >= P (it crosses the seam), else at r + row_k.
  std::int64_t period = 0;
  const std::int32_t* step = nullptr;
  const std::int32_t* sure_step = nullptr;
  // Per (s, a): rows whose pair does not use the plain stencil, as runs [run_begin, run_end)
  // of class run_cls (the PairClass value: 1 goal sink, 2 violation sink, 3 wrapped stencil), CSR
  // by run_ptr (S · num_actions + 1 entries).
  const std::int32_t* run_ptr = nullptr;
  const std::int32_t* run_begin = nullptr;
  const std::int32_t* run_end = nullptr;
  const std::uint8_t* run_cls = nullptr;
  double sink_value[3] = {0, 1, -1};
  // Per column s: the runs of terminal (goal or violation) nodes, which keep their values.
  const std::int32_t* term_ptr = nullptr;
  const std::int32_t* term_begin = nullptr;
  const std::int32_t* term_end = nullptr;
};

// Computes column s of γ max_a Q into out_col (rows entries; terminal rows keep their value
// from cur) and returns max_r |new - old| with old = cur's column s. Stencil entry k reads
// column col_k from `cur` when blk_lo <= col_k < blk_hi, else from `prev`. `acc` is
// scratch of `rows` doubles. out_col may be cur's column s itself (in place).
// Three forms per instruction set: float64 values; float32 values (read widened, Q in
// float64, the new value rounded to nearest float32, the change that of the stored value);
// float32 values read and the float64 result written (the certifying application of a
// float32 solve).
using ColumnKernelFn = double (*)(const ColumnKernelArgs&, double gamma, std::int64_t s,
                                  const double* cur, const double* prev, std::int64_t blk_lo,
                                  std::int64_t blk_hi, double* out_col, double* acc);
using ColumnKernelF32Fn = double (*)(const ColumnKernelArgs&, double gamma, std::int64_t s,
                                     const float* cur, const float* prev, std::int64_t blk_lo,
                                     std::int64_t blk_hi, float* out_col, double* acc);
using ColumnKernelF32To64Fn = double (*)(const ColumnKernelArgs&, double gamma, std::int64_t s,
                                         const float* cur, const float* prev,
                                         std::int64_t blk_lo, std::int64_t blk_hi,
                                         double* out_col, double* acc);
#define FRDP_DECLARE_COLUMN_KERNELS(Name)                                                      \
  double Name(const ColumnKernelArgs&, double, std::int64_t, const double*, const double*,     \
              std::int64_t, std::int64_t, double*, double*);                                   \
  double Name##F32(const ColumnKernelArgs&, double, std::int64_t, const float*, const float*,  \
                   std::int64_t, std::int64_t, float*, double*);                               \
  double Name##F32To64(const ColumnKernelArgs&, double, std::int64_t, const float*,            \
                       const float*, std::int64_t, std::int64_t, double*, double*);
FRDP_DECLARE_COLUMN_KERNELS(ColumnKernelGeneric)
FRDP_DECLARE_COLUMN_KERNELS(ColumnKernelAvx2)
FRDP_DECLARE_COLUMN_KERNELS(ColumnKernelAvx512)
#undef FRDP_DECLARE_COLUMN_KERNELS

}  // namespace frdp::internal
