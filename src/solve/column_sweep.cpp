#include "solve/column_sweep.h"

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "common/error.h"
#include "common/memory.h"

namespace frdp {

bool SimdLevelSupported(SimdLevel l) {
  switch (l) {
    case SimdLevel::kAuto:
    case SimdLevel::kGeneric: return true;
#if defined(FRDP_X86_KERNELS)
    case SimdLevel::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdLevel::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx2") &&
             __builtin_cpu_supports("fma");
#endif
    default: return false;
  }
}

SimdLevel BestSimdLevel() {
  SimdLevel cap = SimdLevel::kAvx512;
  if (const char* env = std::getenv("FRDP_SIMD"); env && *env) {
    cap = ParseEnum<SimdLevel>(env);
    if (cap == SimdLevel::kAuto) cap = SimdLevel::kAvx512;
  }
  for (SimdLevel l : {SimdLevel::kAvx512, SimdLevel::kAvx2})
    if (static_cast<int>(l) <= static_cast<int>(cap) && SimdLevelSupported(l)) return l;
  return SimdLevel::kGeneric;
}

bool ColumnSweep::Applies(const TableLayout& l) {
  // Drift-free axes leading with none periodic (s = i mod sub_size, no wrapped pairs), or in
  // addition one trailing periodic axis (wrapped pairs read their seam-crossing entries one
  // period back).
  const bool leading = l.sub_div == 1 && l.wrap_axes.empty();
  return l.invariant() && (leading || l.TrailingPeriod() > 0) && l.sub_size > 0 && l.K >= 1;
}

bool ColumnSweep::PreferredByDefault(const TableLayout& l) {
  return Applies(l) && l.TrailingPeriod() == 0;
}

double ColumnSweep::PlanBytes(const TableLayout& l) {
  if (!Applies(l)) return 0.0;
  // int32 column and row per entry (and step along the trailing axis); at most one run of
  // wrapped pairs per P rows of a (sub-node, action), 9 bytes each.
  const double wraps = static_cast<double>(l.wrap_axes.size());
  const double SA = double(l.sub_size) * l.num_actions;
  double plan = SA * l.K * (8.0 + 4.0 * wraps);
  if (wraps > 0) plan += double(l.num_nodes) * l.num_actions / l.TrailingPeriod() * 9.0;
  // Where the rows lead the sink and terminal runs are the table's own (its record of pair
  // classes and node kinds). Otherwise the plan makes them: 9 bytes each, CSR by an int32
  // per (s, a) or column, at their budgets, which the constructor enforces.
  if (!l.RowsLead())
    plan += SA * (4.0 + 9.0 * l.SinkRunBudget()) +
            double(l.sub_size) * (4.0 + 9.0 * l.TerminalRunBudget());
  return plan;
}

ColumnSweep::ColumnSweep(const SuccessorTable& t, Semantics sem, SimdLevel level) {
  FRDP_THROW_UNLESS(Applies(t), "the column sweep needs a translation-invariant table");
  if (level == SimdLevel::kAuto) level = BestSimdLevel();
  FRDP_THROW_UNLESS(SimdLevelSupported(level),
                    Str("SIMD level ", ToString(level), " is not supported by this build or CPU"));
  level_ = level;
#define FRDP_USE_KERNELS(Name)                  \
  kernel_ = internal::Name;                     \
  kernel_f32_ = internal::Name##F32;            \
  kernel_f32_to_64_ = internal::Name##F32To64;
  FRDP_USE_KERNELS(ColumnKernelGeneric)
#if defined(FRDP_X86_KERNELS)
  if (level == SimdLevel::kAvx2) {
    FRDP_USE_KERNELS(ColumnKernelAvx2)
  }
  if (level == SimdLevel::kAvx512) {
    FRDP_USE_KERNELS(ColumnKernelAvx512)
  }
#endif
#undef FRDP_USE_KERNELS
  const TableLayout& layout = t.layout();
  const std::int64_t S = layout.sub_size, R = t.num_nodes() / S;
  const int A = t.num_actions(), K = t.stencil_size();
  period_ = layout.TrailingPeriod();
  const std::int64_t P = std::max<std::int64_t>(period_, 1);
  columns_ = S;
  args_.rows = R;
  args_.stride = R;
  args_.num_actions = A;
  args_.K = K;
  args_.sure = sem == Semantics::kSure;
  args_.period = period_;

  // Stencils. Node i of column s, row r: i = (r / P · S + s) · P + r % P (P = 1: r S + s).
  // An entry's offset o is (Δq · S + Δs) · P + σ with σ its step along the periodic axis
  // (wrap_step, in [0, P]; σ = 0 without one), so its source is column (s + Δs) mod S at
  // row offset floor((s + Δs) / S) · P + σ (one period less where r % P + σ ≥ P).
  const std::int64_t entries = S * A * K;
  col_.resize(entries);
  row_.resize(entries);
  if (period_ > 0) step_.resize(entries);
  if (args_.sure) {
    sure_col_.resize(entries);
    sure_row_.resize(entries);
    if (period_ > 0) sure_step_.resize(entries);
  }
#pragma omp parallel for schedule(static)
  for (std::int64_t s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a) {
      const std::int64_t e = (s * A + a) * K;  // SubStencil's order
      const StencilView st = t.SubStencil(s, a);
      const std::int32_t* wrap_step = period_ > 0 ? t.WrapSteps(s, a) : nullptr;
      for (int k = 0; k < K; ++k) {
        const std::int64_t sigma = period_ > 0 ? wrap_step[k] : 0;
        const std::int64_t q = st.idx[k] - sigma;
        FRDP_ASSERT(q % P == 0);
        const std::int64_t j = s + q / P;
        const std::int64_t rk = j >= 0 ? j / S : -((-j + S - 1) / S);
        col_[e + k] = static_cast<std::int32_t>(j - rk * S);
        row_[e + k] = static_cast<std::int32_t>(rk * P + sigma);
        if (period_ > 0) step_[e + k] = static_cast<std::int32_t>(sigma);
      }
      if (args_.sure) {
        int m = 0;
        for (int k = 0; k < K; ++k)
          if (st.w[k] > 0) {
            sure_col_[e + m] = col_[e + k];
            sure_row_[e + m] = row_[e + k];
            if (period_ > 0) sure_step_[e + m] = step_[e + k];
            ++m;
          }
        FRDP_ASSERT(m > 0);
        for (int k = m; k < K; ++k) {
          sure_col_[e + k] = sure_col_[e];
          sure_row_[e + k] = sure_row_[e];
          if (period_ > 0) sure_step_[e + k] = sure_step_[e];
        }
      }
    }
  }

  // Sink runs per (s, a) over r, and terminal-node runs per column: the table's own where the
  // rows lead, else scanned from its per-node classes and kinds (with the wrapped pairs'
  // runs, at most one per line of P rows).
  sinks_ = t.class_runs();
  terms_ = t.kind_runs();
  if (!sinks_) {
    const double values = 16.0 * double(t.num_nodes());
    auto within = [&](const char* what, double budget) {
      // Beyond the budget the estimate printed before the table was built is exceeded by 9
      // bytes a run: that, and the value arrays still to come, must fit in what is left.
      return [=](std::int64_t runs) {
        const double excess = 9.0 * (double(runs) - budget);
        if (excess > 0)
          RequireMemory(Str("the column sweep's ", what, " (", runs, " runs, beyond the budget of ",
                            budget, ") and the value arrays"),
                        excess + values, 0);
      };
    };
    own_sinks_ = ScanRowRuns(
        S, R, A,
        [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
          const std::int64_t i = NodeOf(s, r);
          for (int a = 0; a < A; ++a) c[a] = static_cast<std::uint8_t>(t.pair_class(i, a));
        },
        within("sink runs",
               (layout.SinkRunBudget() + (period_ > 0 ? layout.RowLines() : 0.0)) * double(S * A)));
    own_terms_ = ScanRowRuns(
        S, R, 1,
        [&](std::int64_t s, std::int64_t r, std::uint8_t* c) {
          c[0] = t.kind(NodeOf(s, r)) != NodeKind::kFree ? 1 : 0;
        },
        within("terminal runs", layout.TerminalRunBudget() * double(S)));
    sinks_ = &own_sinks_;
    terms_ = &own_terms_;
  }
  args_.col = col_.data();
  args_.row = row_.data();
  args_.w = t.SubStencil(0, 0).w;
  args_.sure_col = sure_col_.data();
  args_.sure_row = sure_row_.data();
  args_.step = step_.data();
  args_.sure_step = sure_step_.data();
  args_.run_ptr = sinks_->ptr.data();
  args_.run_begin = sinks_->begin.data();
  args_.run_end = sinks_->end.data();
  args_.run_cls = sinks_->code.data();
  args_.sink_value[1] = 1.0;   // the goal sink
  args_.sink_value[2] = -1.0;  // the violation sink
  args_.term_ptr = terms_->ptr.data();
  args_.term_begin = terms_->begin.data();
  args_.term_end = terms_->end.data();
}

namespace {
constexpr std::int64_t kTile = 64;
}

template <typename T>
void ColumnSweep::ToColumnsOf(const double* F, T* Ft) const {
  const std::int64_t S = columns_, R = args_.rows, st = args_.stride;
#pragma omp parallel for schedule(static) collapse(2)
  for (std::int64_t r0 = 0; r0 < R; r0 += kTile)
    for (std::int64_t s0 = 0; s0 < S; s0 += kTile)
      for (std::int64_t s = s0; s < std::min(S, s0 + kTile); ++s)
        for (std::int64_t r = r0; r < std::min(R, r0 + kTile); ++r)
          Ft[s * st + r] = static_cast<T>(F[NodeOf(s, r)]);
}

void ColumnSweep::ToColumns(const double* F, double* Ft) const { ToColumnsOf(F, Ft); }

void ColumnSweep::ToColumns(const double* F, float* Yt) const { ToColumnsOf(F, Yt); }

void ColumnSweep::FromColumns(const double* Ft, double* F) const {
  const std::int64_t S = columns_, R = args_.rows, st = args_.stride;
#pragma omp parallel for schedule(static) collapse(2)
  for (std::int64_t r0 = 0; r0 < R; r0 += kTile)
    for (std::int64_t s0 = 0; s0 < S; s0 += kTile)
      for (std::int64_t r = r0; r < std::min(R, r0 + kTile); ++r)
        for (std::int64_t s = s0; s < std::min(S, s0 + kTile); ++s) F[NodeOf(s, r)] = Ft[s * st + r];
}

double ColumnSweep::Jacobi(double gamma, const double* Ft, double* Gt, std::int64_t lo,
                           std::int64_t hi) const {
  if (hi < 0) hi = columns_;
  double change = 0;
#pragma omp parallel reduction(max : change)
  {
    std::vector<double> acc(args_.rows);
#pragma omp for schedule(static)
    for (std::int64_t s = lo; s < hi; ++s)
      change = std::max(
          change, kernel_(args_, gamma, s, Ft, Ft, 0, columns_, Gt + s * args_.stride, acc.data()));
  }
  return change;
}

double ColumnSweep::JacobiToNodes(double gamma, const float* Yt, double* G) const {
  const std::int64_t S = columns_, R = args_.rows;
  // Tiles of up to 64 columns, computed into a per-thread buffer of at most
  // max(rows, 8192) doubles (what the memory estimate leaves to the process's slack, as the
  // kernel's own row scratch) and written out row by row (runs of consecutive nodes when
  // the drift-free axes lead).
  const std::int64_t tile = std::clamp<std::int64_t>(8192 / std::max<std::int64_t>(R, 1), 1, kTile);
  const std::int64_t tiles = (S + tile - 1) / tile;
  double change = 0;
#pragma omp parallel reduction(max : change)
  {
    std::vector<double> acc(R), buf(tile * R);
#pragma omp for schedule(static)
    for (std::int64_t q = 0; q < tiles; ++q) {
      const std::int64_t s0 = q * tile, s1 = std::min(S, s0 + tile);
      for (std::int64_t s = s0; s < s1; ++s)
        change = std::max(change, kernel_f32_to_64_(args_, gamma, s, Yt, Yt, 0, S,
                                                    buf.data() + (s - s0) * R, acc.data()));
      for (std::int64_t r = 0; r < R; ++r)
        for (std::int64_t s = s0; s < s1; ++s) G[NodeOf(s, r)] = buf[(s - s0) * R + r];
    }
  }
  return change;
}

std::vector<std::int64_t> ColumnSweep::UniformBlocks(std::int64_t columns, int blocks) {
  std::vector<std::int64_t> bounds(blocks + 1);
  for (int b = 0; b <= blocks; ++b) bounds[b] = columns * b / blocks;
  return bounds;
}

namespace {

template <typename T>
void Snapshot(const T* Ft, T* prev, std::int64_t n) {
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < n; ++i) prev[i] = Ft[i];
}

std::vector<int> AllBlocks(int blocks) {
  std::vector<int> all(blocks);
  for (int b = 0; b < blocks; ++b) all[b] = b;
  return all;
}

}  // namespace

double ColumnSweep::GaussSeidel(double gamma, double* Ft, double* prev, int blocks,
                                bool reverse) const {
  FRDP_ASSERT(blocks >= 1);
  if (blocks > 1) Snapshot(Ft, prev, column_values());
  return GaussSeidelBlocks(gamma, Ft, blocks > 1 ? prev : Ft, UniformBlocks(columns_, blocks),
                           AllBlocks(blocks), reverse);
}

double ColumnSweep::GaussSeidel(double gamma, float* Yt, float* prev, int blocks,
                                bool reverse) const {
  FRDP_ASSERT(blocks >= 1);
  if (blocks > 1) Snapshot(Yt, prev, column_values());
  return GaussSeidelOn(kernel_f32_, gamma, Yt, blocks > 1 ? prev : Yt,
                       UniformBlocks(columns_, blocks), AllBlocks(blocks), reverse);
}

double ColumnSweep::GaussSeidelBlocks(double gamma, double* Ft, const double* other,
                                      const std::vector<std::int64_t>& bounds,
                                      const std::vector<int>& which, bool reverse) const {
  return GaussSeidelOn(kernel_, gamma, Ft, other, bounds, which, reverse);
}

template <typename T, typename Kernel>
double ColumnSweep::GaussSeidelOn(Kernel kernel, double gamma, T* Ft, const T* other,
                                  const std::vector<std::int64_t>& bounds,
                                  const std::vector<int>& which, bool reverse) const {
  internal::ColumnKernelArgs args = args_;
  args.reverse = reverse;
  const int n = static_cast<int>(which.size());
  double change = 0;
#pragma omp parallel reduction(max : change)
  {
    std::vector<double> acc(args.rows);
#pragma omp for schedule(dynamic, 1)
    for (int q = 0; q < n; ++q) {
      const std::int64_t lo = bounds[which[q]], hi = bounds[which[q] + 1];
      for (std::int64_t k = lo; k < hi; ++k) {
        const std::int64_t s = reverse ? lo + hi - 1 - k : k;
        change = std::max(change, kernel(args, gamma, s, Ft, other, lo, hi,
                                         Ft + s * args.stride, acc.data()));
      }
    }
  }
  return change;
}

std::pair<std::int64_t, std::int64_t> ColumnSweep::ReadColumns(std::int64_t lo,
                                                               std::int64_t hi) const {
  const std::int64_t per = static_cast<std::int64_t>(args_.num_actions) * args_.K;
  std::int64_t first = lo, last = hi;
  for (std::int64_t e = lo * per; e < hi * per; ++e) {
    first = std::min<std::int64_t>(first, col_[e]);
    last = std::max<std::int64_t>(last, col_[e] + 1);
  }
  return {first, last};
}

}  // namespace frdp
