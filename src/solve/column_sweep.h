// The risky-Bellman sweep D* on a translation-invariant successor table, vectorised along
// the drift-free axes (SPEC §1; the operator is the one of solve/risky_bellman.h, eq. 9).
//
// With invariant storage the stencil (offsets relative to the node, weights) of a pair
// depends only on the sub-node s and the action a; the nodes sharing s are its rows r over
// the drift-free axes: i = r · sub_size + s when those axes lead, and
// i = (r / P · sub_size + s) · P + r % P when a periodic drift-free axis of P nodes trails
// (quad-track's phase). ColumnSweep keeps the values transposed ("columns":
// Ft[s · rows + r]), so that for one (s, a) the Q of all r is a few shifted contiguous
// arrays combined with fixed weights — straight-line SIMD. Pairs whose successor is a sink
// (PairClass kGoal or kViolation), and those whose stencil crosses the periodic seam
// (kWraps, read with the crossing entries one period back), are run-length encoded per
// (s, a) over r, and terminal nodes per column. The result is the same operator up to
// floating-point rounding (summation order, FMA contraction), so the same fixed point and
// certificate.
//
// The kernel is compiled for SSE2 (generic), AVX2+FMA (x86-64-v3) and AVX-512
// (x86-64-v4); the best one the CPU supports is chosen at run time (SimdLevel::kAuto), or
// the environment variable FRDP_SIMD=generic|avx2|avx512 caps the choice.
//
// Gauss–Seidel ("column GS"): the columns are cut into a fixed number of contiguous blocks
// that run in parallel; within a block, columns are updated in order in place (column s
// reads the new values of the block's earlier columns), and each column as a Jacobi block
// (its own old values); other blocks are read from the sweep's snapshot. Every update is a
// γ-contraction towards F*, and the partition does not depend on the thread count, so
// results are bitwise identical for any number of threads.
//
//   ColumnSweep cs(table, Semantics::kExpected);
//   std::vector<double> Ft(cs.column_values()), Gt(cs.column_values());
//   cs.ToColumns(F.data(), Ft.data());
//   double change = cs.Jacobi(gamma, Ft.data(), Gt.data());   // Gt = D* Ft
//   cs.FromColumns(Gt.data(), F.data());
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/enum_names.h"
#include "dynamics/successors.h"
#include "solve/column_kernel.h"
#include "solve/q_value.h"

namespace frdp {

enum class SimdLevel { kAuto, kGeneric, kAvx2, kAvx512 };
template <>
struct EnumNames<SimdLevel> {
  static constexpr std::string_view kWhat = "SIMD level";
  static constexpr EnumName<SimdLevel> kTable[] = {
      {SimdLevel::kAuto, "auto"},
      {SimdLevel::kGeneric, "generic"},
      {SimdLevel::kAvx2, "avx2"},
      {SimdLevel::kAvx512, "avx512"}};
};
/// The widest kernel this build has and this CPU runs, capped by FRDP_SIMD if set.
SimdLevel BestSimdLevel();
/// Whether this build and CPU can run `level` (kAuto and kGeneric always).
bool SimdLevelSupported(SimdLevel level);

class ColumnSweep {
 public:
  /// Whether a table of this layout admits the column sweep: invariant storage with the
  /// drift-free axes leading (sub_div = 1) and none periodic, or leading plus one trailing
  /// periodic axis (sub_div = its nodes). Scattered layouts (sub_div = 0) do not.
  static bool Applies(const TableLayout& layout);
  static bool Applies(const SuccessorTable& t) { return Applies(t.layout()); }
  /// Whether the default kernel (auto) takes it: where it Applies with the drift-free axes
  /// leading only. With a trailing periodic axis the scalar sweep, which visits free nodes
  /// only, can be faster (bench/README.md), so there it runs only when asked for.
  static bool PreferredByDefault(const TableLayout& layout);
  static bool PreferredByDefault(const SuccessorTable& t) { return PreferredByDefault(t.layout()); }
  /// Bytes the plan of a table of this layout holds at most (0 where it does not Apply):
  /// source column and row per sub-node stencil entry, the steps along a trailing periodic
  /// axis, the runs of wrapped pairs, and, unless the rows lead (the table's own runs are
  /// read then, TableLayout::RowsLead), the sink and terminal runs at the layout's budgets.
  static double PlanBytes(const TableLayout& layout);
  /// Plans the sweep (stencils per column, sink runs); `t` must outlive the object.
  /// Throws UserError if !Applies(t), `level` is not supported here, or the table's runs
  /// exceed the budgets by more than the memory left.
  ColumnSweep(const SuccessorTable& t, Semantics sem, SimdLevel level = SimdLevel::kAuto);

  SimdLevel level() const { return level_; }
  std::int64_t rows() const { return args_.rows; }
  std::int64_t columns() const { return columns_; }
  /// Size of a transposed value array.
  std::int64_t column_values() const { return columns_ * args_.stride; }
  /// Runs of sink pairs the sweep reads (9 bytes each; the table's own where the rows lead).
  std::int64_t sink_runs() const { return sinks_->runs(); }

  /// The node at row r of column s.
  std::int64_t NodeOf(std::int64_t s, std::int64_t r) const {
    if (period_ == 0) return r * columns_ + s;
    return (r / period_ * columns_ + s) * period_ + r % period_;
  }
  /// Node-order values (num_nodes entries, sinks not read) to columns, and back (writes
  /// num_nodes entries).
  void ToColumns(const double* F, double* Ft) const;
  void FromColumns(const double* Ft, double* F) const;
  /// The same into float32 columns (each value rounded to nearest).
  void ToColumns(const double* F, float* Yt) const;
  /// Gt = D* Ft (terminal nodes copied) on the columns [lo, hi) (default all); returns
  /// ‖Gt - Ft‖∞ there.
  double Jacobi(double gamma, const double* Ft, double* Gt, std::int64_t lo = 0,
                std::int64_t hi = -1) const;
  /// Block b of `blocks` uniform blocks covers the columns [bounds[b], bounds[b+1]) with
  /// bounds[b] = columns · b / blocks (blocks + 1 entries).
  static std::vector<std::int64_t> UniformBlocks(std::int64_t columns, int blocks);
  /// One column Gauss–Seidel sweep in place on Ft with `blocks` uniform blocks (≥ 1; `prev`,
  /// column_values() entries, receives the snapshot when blocks > 1); returns the change.
  /// `reverse`: each block's columns, and each column's row chunks, last to first.
  double GaussSeidel(double gamma, double* Ft, double* prev, int blocks,
                     bool reverse = false) const;
  /// The same sweep on float32 columns: each new value is computed in float64 from the
  /// float32 values and stored rounded to nearest; the change is that of the stored values.
  double GaussSeidel(double gamma, float* Yt, float* prev, int blocks, bool reverse = false) const;
  /// G = D* Yt computed in float64 from float32 columns, written in node order (num_nodes
  /// entries of G; sinks not written) without a float64 column array (a tile of columns
  /// per thread); returns ‖G - Yt‖∞ exactly as the float64 Jacobi would on Yt widened.
  double JacobiToNodes(double gamma, const float* Yt, double* G) const;
  /// The same sweep on the blocks [bounds[b], bounds[b+1]) for b in `which` only, reading
  /// the columns outside a block from `other` (the snapshot, or Ft itself where no other
  /// block of this sweep writes them). Blocks are independent within a sweep: any subset,
  /// in any order or in parallel, gives the same values.
  double GaussSeidelBlocks(double gamma, double* Ft, const double* other,
                           const std::vector<std::int64_t>& bounds, const std::vector<int>& which,
                           bool reverse) const;
  /// [first, last) of the columns the stencils of columns [lo, hi) read.
  std::pair<std::int64_t, std::int64_t> ReadColumns(std::int64_t lo, std::int64_t hi) const;

 private:
  template <typename T, typename Kernel>
  double GaussSeidelOn(Kernel kernel, double gamma, T* Ft, const T* other,
                       const std::vector<std::int64_t>& bounds, const std::vector<int>& which,
                       bool reverse) const;
  template <typename T>
  void ToColumnsOf(const double* F, T* Ft) const;
  internal::ColumnKernelArgs args_;
  internal::ColumnKernelFn kernel_ = nullptr;
  internal::ColumnKernelF32Fn kernel_f32_ = nullptr;
  internal::ColumnKernelF32To64Fn kernel_f32_to_64_ = nullptr;
  SimdLevel level_ = SimdLevel::kGeneric;
  std::int64_t columns_ = 0;
  std::int64_t period_ = 0;  // nodes of the trailing periodic axis, 0 if none
  std::vector<std::int32_t> col_, row_, sure_col_, sure_row_, step_, sure_step_;
  const RowRuns* sinks_ = nullptr;  // the table's runs, or own_sinks_
  const RowRuns* terms_ = nullptr;  // the table's runs, or own_terms_
  RowRuns own_sinks_, own_terms_;
};

}  // namespace frdp
