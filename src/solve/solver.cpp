#include "solve/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "solve/column_sweep.h"
#include "solve/sweep_loop.h"

namespace frdp {

bool SolverOptions::IsValid(std::string* why) const {
  if (!(tol > 0 && std::isfinite(tol))) {
    *why = Str("tol must be a finite number > 0, got ", tol);
    return false;
  }
  if (blocks < 0) {
    *why = Str("blocks must be >= 0 (0: automatic), got ", blocks);
    return false;
  }
  if (max_sweeps < 1) {
    *why = Str("max_sweeps must be >= 1, got ", max_sweeps);
    return false;
  }
  return true;
}

namespace {

// The loop of solve/sweep_loop.h on values F in whatever layout the path keeps them, with
// the per-sweep change history and progress.
template <typename GsSweep, typename JacobiApply>
void SweepLoop(const SolverOptions& opt, Progress& progress, SolveSummary& sum,
               std::vector<double>& F, std::vector<double>& next, GsSweep gs,
               JacobiApply jacobi) {
  CertifiedSweepLoop(opt, sum, F, next, gs, jacobi, HistoryHooks(sum, progress));
}

void CheckArguments(const SolverOptions& opt, double gamma) {
  std::string why;
  FRDP_THROW_UNLESS(opt.IsValid(&why), "solver options: " + why);
  FRDP_THROW_UNLESS(gamma > 0 && gamma < 1, Str("gamma must be in (0, 1), got ", gamma));
}

void Finish(double gamma, std::chrono::steady_clock::time_point start, Progress& progress,
            SolveSummary& sum) {
  sum.bound = gamma / (1 - gamma) * sum.residual;
  sum.seconds = SecondsSince(start);
  char detail[96];
  std::snprintf(detail, sizeof detail, "%lld sweeps, residual %.3g",
                static_cast<long long>(sum.sweeps), sum.residual);
  progress.End(detail);
}

// The start of a sweep: t.InitialValues(), with `start` on the free nodes if it is given
// (in start's own buffer: no second node array).
std::vector<double> StartValues(const SuccessorTable& t, std::vector<double> start) {
  if (start.empty()) return t.InitialValues();
  const std::int64_t n = t.num_nodes();
  FRDP_THROW_UNLESS(static_cast<std::int64_t>(start.size()) == n ||
                        static_cast<std::int64_t>(start.size()) == n + 2,
                    Str("a start of ", start.size(), " values for a table of ", n, " nodes"));
  start.resize(n + 2);
  for (std::int64_t i = 0; i < n; ++i) {
    const NodeKind k = t.kind(i);
    if (k == NodeKind::kGoal) start[i] = 1.0;
    if (k == NodeKind::kViolation) start[i] = -1.0;
    FRDP_THROW_UNLESS(std::isfinite(start[i]), Str("start value at node ", i, " is not finite"));
  }
  start[t.goal_sink()] = 1.0;
  start[t.violation_sink()] = -1.0;
  return start;
}

// D* in node order, block Gauss–Seidel (solve/sweep_loop.h) or Jacobi. `value(read, i)` is
// γ·max Q at node i, reading values through `read(j)`; `jacobi(F, out)` applies the operator
// to all nodes and returns the change.
template <typename NodeValue, typename JacobiApply>
FrSolution Iterate(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                   Progress& progress, const std::string& what, std::vector<double> F_start,
                   NodeValue value, JacobiApply jacobi) {
  CheckArguments(opt, gamma);
  const auto start = std::chrono::steady_clock::now();
  FrSolution s;
  SolveSummary& sum = s.summary;
  sum.kernel = "scalar";
  std::vector<double> F = StartValues(t, std::move(F_start)), next;
  BlockGaussSeidel block_gs(t, true, opt.blocks);
  progress.Begin(what);
  auto gs = [&](std::vector<double>& F) { return block_gs(F, value); };
  SweepLoop(opt, progress, sum, F, next, gs, jacobi);
  Finish(gamma, start, progress, sum);
  s.F = std::move(F);
  return s;
}

// D* by the column sweep (solve/column_sweep.h): values kept transposed for the whole
// solve; the same loop and stopping rule as Iterate.
FrSolution IterateColumns(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                          Progress& progress, const std::string& what,
                          std::vector<double> F_start) {
  CheckArguments(opt, gamma);
  const auto start = std::chrono::steady_clock::now();
  FrSolution s;
  SolveSummary& sum = s.summary;
  const ColumnSweep cs(t, opt.semantics, opt.simd);
  sum.kernel = "columns/" + ToString(cs.level());
  // Two value arrays at any time: F (columns) and `next`, which receives the certifying
  // Jacobi applications and, in between, the Gauss–Seidel sweeps' snapshots (a snapshot is
  // dead once its sweep is done, and a Jacobi output is swapped into F at once).
  std::vector<double> F(cs.column_values()), next;
  {
    const std::vector<double> F0 = StartValues(t, std::move(F_start));  // freed before `next`
    cs.ToColumns(F0.data(), F.data());
  }
  next.resize(cs.column_values());
  const int blocks = ColumnBlocks(t, cs.columns(), opt.blocks);
  std::int64_t gs_sweeps = 0;
  progress.Begin(what);
  SweepLoop(
      opt, progress, sum, F, next,
      [&](std::vector<double>& X) {
        // Symmetric Gauss–Seidel: the order alternates, so that values propagate forwards
        // and backwards along both the columns and the rows.
        const bool reverse = (gs_sweeps++ % 2) == 1;
        return cs.GaussSeidel(gamma, X.data(), next.data(), blocks, reverse);
      },
      [&](const std::vector<double>& X, std::vector<double>& out) {
        return cs.Jacobi(gamma, X.data(), out.data());
      });
  Finish(gamma, start, progress, sum);
  std::vector<double>().swap(next);  // freed (`next = {}` would keep its capacity)
  s.F.resize(t.num_nodes() + 2);
  cs.FromColumns(F.data(), s.F.data());
  s.F[t.goal_sink()] = 1.0;  // the sinks, as InitialValues has them
  s.F[t.violation_sink()] = -1.0;
  return s;
}

// The same solve with float32 columns (SolverOptions::precision, solver.h): float32
// Gauss–Seidel sweeps in place, float64 certifications G = D* Y written straight into the
// returned node-order array. Value arrays alive together: Y (4 bytes per node) and either
// the sweeps' float32 snapshot (4, blocks > 1) or G (8): the snapshot is freed before each
// certification and made again after a failed one.
FrSolution IterateColumnsF32(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                             Progress& progress, const std::string& what,
                             std::vector<double> F_start) {
  CheckArguments(opt, gamma);
  FRDP_THROW_UNLESS(opt.method == Method::kGaussSeidel,
                    "precision float32 runs Gauss-Seidel sweeps: use --method gauss-seidel or "
                    "--precision float64");
  const auto start = std::chrono::steady_clock::now();
  FrSolution s;
  SolveSummary& sum = s.summary;
  const ColumnSweep cs(t, opt.semantics, opt.simd);
  sum.kernel = "columns/" + ToString(cs.level()) + "/float32";
  std::vector<float> Y(cs.column_values()), snapshot;
  {
    const std::vector<double> F0 = StartValues(t, std::move(F_start));
    cs.ToColumns(F0.data(), Y.data());
  }
  const int blocks = ColumnBlocks(t, cs.columns(), opt.blocks);
  const std::int64_t n = t.num_nodes();
  std::int64_t gs_sweeps = 0;
  progress.Begin(what);
  // The change of a float32 sweep at the values' resolution: 4 units in the last place of
  // values below 1 in magnitude (ulp 2^-24 on [0.5, 1)).
  constexpr double kResolution = 4.0 / (1 << 24);
  CertifiedLoop(
      opt, sum,
      [&]() {
        std::vector<double>().swap(s.F);
        if (blocks > 1 && snapshot.empty()) snapshot.resize(cs.column_values());
        const bool reverse = (gs_sweeps++ % 2) == 1;
        return cs.GaussSeidel(gamma, Y.data(), snapshot.data(), blocks, reverse);
      },
      [&]() {
        std::vector<float>().swap(snapshot);
        s.F.resize(n + 2);
        return cs.JacobiToNodes(gamma, Y.data(), s.F.data());
      },
      HistoryHooks(sum, progress), kResolution);
  Finish(gamma, start, progress, sum);
  std::vector<float>().swap(Y);
  s.F[t.goal_sink()] = 1.0;
  s.F[t.violation_sink()] = -1.0;
  return s;
}

}  // namespace

int ColumnBlocks(const SuccessorTable& t, std::int64_t columns, int requested) {
  if (requested > 0) return static_cast<int>(std::min<std::int64_t>(requested, columns));
  const std::int64_t nf = static_cast<std::int64_t>(t.free_nodes().size());
  constexpr int kBlocks = BlockGaussSeidel::kBlocks;
  return nf >= kBlocks * BlockGaussSeidel::kMinNodesPerBlock && columns >= kBlocks ? kBlocks : 1;
}

FrSolution SolveRiskyBellman(const SuccessorTable& t, double gamma, const SolverOptions& opt,
                             Progress& progress, std::vector<double> F_start) {
  const Semantics sem = opt.semantics;
  const bool columns = opt.kernel == SweepKernel::kColumns ||
                       (opt.kernel == SweepKernel::kAuto && ColumnSweep::PreferredByDefault(t));
  FRDP_THROW_UNLESS(
      !columns || ColumnSweep::Applies(t),
      "solver kernel 'columns' needs a translation-invariant successor table with the "
      "drift-free axes leading (and at most one periodic one trailing); use "
      "--kernel auto or scalar");
  FRDP_THROW_UNLESS(columns || opt.precision == Precision::kFloat64,
                    "precision float32 needs the column kernel (a translation-invariant "
                    "successor table with the drift-free axes leading); use --precision "
                    "float64 here");
  const std::string what = "risky Bellman " + ToString(opt.method);
  FrSolution s = columns && opt.precision == Precision::kFloat32
                     ? IterateColumnsF32(t, gamma, opt, progress, what, std::move(F_start))
                 : columns ? IterateColumns(t, gamma, opt, progress, what, std::move(F_start))
                           : Iterate(
                               t, gamma, opt, progress, what, std::move(F_start),
                               [&](const auto& read, std::int64_t i) {
                                 return gamma * MaxQRead(t, read, i, sem, nullptr);
                               },
                               [&](const std::vector<double>& F, std::vector<double>& out) {
                                 return ApplyRiskyBellman(t, gamma, F, out, sem);
                               });
  GreedyRiskyPolicy(t, s.F, sem, s.policy);
  return s;
}

}  // namespace frdp
